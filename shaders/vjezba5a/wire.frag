#version 330 core
// Wires in the object's colour: the renderer sets the material per object, and its diffuse
// colour tells the instances apart.
struct Material {
    vec3 ambient;
    vec3 diffuse;
    vec3 specular;
    float shininess;
};
uniform Material u_material;
out vec4 frag_color;

void main()
{
    frag_color = vec4(u_material.diffuse, 1.0);
}

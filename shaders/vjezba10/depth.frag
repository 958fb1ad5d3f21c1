#version 330 core
// Pass 1 writes no colour (the framebuffer has none): the z-buffer alone, the fragment's depth as
// seen from the light, is what pass 2 needs.
void main()
{
}

//! Lab 4's plane test on the manual's `kocka.obj` as the importer reads it: 12 planes, all facing
//! outwards, so the centre lies below every one of them.

use irg_core::assets::{import::load_model, Assets};
use irg_core::geometry::Aabb;
use irg_core::glam::Vec3;
use vjezba4::{classify_point_convex, planes_of, point_in_mesh_ray_cast, BodyPoint};

#[test]
fn kocka_planes_face_outwards_and_hold_the_centre() {
    let path = Assets::locate()
        .and_then(|a| a.resource("kocka.obj"))
        .unwrap_or_else(|e| panic!("{e}"));
    let model = load_model(&path).unwrap_or_else(|e| panic!("{e}"));
    let mesh = &model.meshes[0];
    let (positions, indices) = (&mesh.positions, &mesh.indices);
    let planes = planes_of(positions, indices).unwrap();
    assert_eq!(planes.len(), 12);
    let centre = Aabb::from_points(positions).unwrap().centre();
    assert_eq!(centre, Vec3::splat(0.5));
    for (k, plane) in planes.iter().enumerate() {
        assert!(
            plane.signed_distance(centre) < -0.49,
            "triangle {k} faces inwards: {plane:?}"
        );
    }
    assert_eq!(
        classify_point_convex(&planes, centre, 1e-5),
        BodyPoint::Inside
    );
    assert!(point_in_mesh_ray_cast(positions, indices, centre).unwrap());
    assert!(!point_in_mesh_ray_cast(positions, indices, Vec3::splat(1.5)).unwrap());
}

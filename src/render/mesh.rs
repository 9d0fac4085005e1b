//! The 3D scene as triangles: [`build`] turns a [`Scene3d`] into one vertex list (position,
//! normal, linear colour) for the scene shader. The ground comes first and casts no shadow;
//! everything after [`Mesh::casters_from`] does. The start and goal markers, the path and the
//! trail are built for one view ([`PixelScale`]): far from the camera they widen so they never
//! drop below a few pixels.

use glam::{DQuat, DVec3, Quat, Vec3};

use super::camera::PixelScale;
use super::colormap::Rgba;
use super::layers::{GOAL, MIN_MARKER_RADIUS_PX, PathStyle, START};
use super::scene3d::{PartKind, PosedPart, RobotPose, Scene3d};
use crate::robot::urdf_import::Shape;

/// Floats per vertex: position (3), normal (3), colour (4, linear RGBA).
pub const FLOATS_PER_VERTEX: usize = 10;

/// How far the ground reaches beyond the map, in cells (at least a metre).
const GROUND_MARGIN_CELLS: f64 = 2.0;
/// The most grid lines drawn per side; denser grids draw every n-th line.
const MAX_GRID_LINES: usize = 200;
/// Heights of the layers lying on the ground, metres (apart, so they never fight in depth).
const GRID_Z_M: f64 = 0.003;
const MARKER_Z_M: f64 = 0.005;
const PATH_Z_M: f64 = 0.007;
const CONTACT_Z_M: f64 = 0.009;
/// Radius of the start and goal markers, in cells.
const MARKER_RADIUS_CELLS: f64 = 0.36;
/// Radius of the CoM trail, metres.
const TRAIL_RADIUS_M: f64 = 0.015;
/// The narrowest the path and the trail are drawn, pixels.
const MIN_LINE_WIDTH_PX: f64 = 2.0;

const GROUND: Rgba = [196, 200, 192, 255];
const FLOOR: Rgba = super::layers::FREE;
const GRID_LINE: Rgba = [168, 170, 166, 255];
const OBSTACLE: Rgba = [98, 102, 122, 255];
const TRAIL: Rgba = [20, 110, 230, 255];
const BODY: Rgba = [70, 128, 180, 255];
const BODY_FRONT: Rgba = [250, 200, 40, 255];
const HIP: Rgba = [64, 64, 70, 255];
const THIGH: Rgba = [214, 214, 220, 255];
const SHANK: Rgba = [176, 178, 190, 255];
const FOOT_IN_CONTACT: Rgba = START;
const FOOT_IN_SWING: Rgba = [255, 150, 0, 255];
const CONTACT_MARKER: Rgba = [46, 160, 67, 200];

/// Triangles, three vertices each, [`FLOATS_PER_VERTEX`] floats a vertex.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Mesh {
    /// The vertex data.
    pub floats: Vec<f32>,
    /// The first vertex of the shadow casters (everything before it lies on the ground).
    pub casters_from: u32,
}

/// An sRGB colour as linear RGBA.
pub(super) fn linear(color: Rgba) -> [f32; 4] {
    let channel = |c: u8| {
        let c = f32::from(c) / 255.0;
        if c <= 0.04045 {
            c / 12.92
        } else {
            ((c + 0.055) / 1.055).powf(2.4)
        }
    };
    [
        channel(color[0]),
        channel(color[1]),
        channel(color[2]),
        f32::from(color[3]) / 255.0,
    ]
}

fn v3(p: [f64; 3]) -> Vec3 {
    DVec3::from_array(p).as_vec3()
}

impl Mesh {
    /// The number of vertices.
    pub fn vertex_count(&self) -> u32 {
        (self.floats.len() / FLOATS_PER_VERTEX) as u32
    }

    fn vertex(&mut self, position: Vec3, normal: Vec3, color: [f32; 4]) {
        self.floats.extend_from_slice(&position.to_array());
        self.floats.extend_from_slice(&normal.to_array());
        self.floats.extend_from_slice(&color);
    }

    /// A flat quad `a b c d` (in order around it) facing `normal`.
    fn quad(&mut self, [a, b, c, d]: [Vec3; 4], normal: Vec3, color: Rgba) {
        let color = linear(color);
        for p in [a, b, c, a, c, d] {
            self.vertex(p, normal, color);
        }
    }

    /// A horizontal rectangle at height `z`.
    fn ground_rect(&mut self, min: [f64; 2], max: [f64; 2], z: f64, color: Rgba) {
        let z = z as f32;
        let (x0, y0, x1, y1) = (min[0] as f32, min[1] as f32, max[0] as f32, max[1] as f32);
        self.quad(
            [
                Vec3::new(x0, y0, z),
                Vec3::new(x1, y0, z),
                Vec3::new(x1, y1, z),
                Vec3::new(x0, y1, z),
            ],
            Vec3::Z,
            color,
        );
    }

    /// A horizontal disc.
    fn disc(&mut self, centre: Vec3, radius: f32, color: Rgba) {
        const SIDES: usize = 24;
        let color = linear(color);
        let at = |k: usize| {
            let a = k as f32 / SIDES as f32 * std::f32::consts::TAU;
            centre + Vec3::new(a.cos(), a.sin(), 0.0) * radius
        };
        for k in 0..SIDES {
            self.vertex(centre, Vec3::Z, color);
            self.vertex(at(k), Vec3::Z, color);
            self.vertex(at(k + 1), Vec3::Z, color);
        }
    }

    /// A box of half-extents `half` turned by `rotation` about its `centre`.
    fn cuboid(&mut self, centre: Vec3, half: Vec3, rotation: Quat, color: Rgba) {
        let axes = [Vec3::X, Vec3::Y, Vec3::Z].map(|axis| rotation * axis);
        let half = half.to_array();
        for (i, &axis) in axes.iter().enumerate() {
            let (u, v) = (axes[(i + 1) % 3], axes[(i + 2) % 3]);
            let (hu, hv) = (half[(i + 1) % 3], half[(i + 2) % 3]);
            for sign in [1.0f32, -1.0] {
                let normal = axis * sign;
                let c = centre + normal * half[i];
                self.quad(
                    [
                        c - u * hu - v * hv,
                        c + u * hu - v * hv,
                        c + u * hu + v * hv,
                        c - u * hu + v * hv,
                    ],
                    normal,
                    color,
                );
            }
        }
    }

    /// An open tube of `radius` from `a` to `b`, `sides` facets, smooth normals.
    fn tube(&mut self, a: Vec3, b: Vec3, radius: f32, sides: usize, color: Rgba) {
        let axis = b - a;
        if axis.length_squared() <= 0.0 {
            return;
        }
        let (u, v) = axis.normalize().any_orthonormal_pair();
        let color = linear(color);
        let ring = |k: usize| {
            let angle = k as f32 / sides as f32 * std::f32::consts::TAU;
            u * angle.cos() + v * angle.sin()
        };
        for k in 0..sides {
            let (n0, n1) = (ring(k), ring(k + 1));
            let corners = [
                (a + n0 * radius, n0),
                (b + n0 * radius, n0),
                (b + n1 * radius, n1),
                (a + n1 * radius, n1),
            ];
            for index in [0, 1, 2, 0, 2, 3] {
                let (p, n) = corners[index];
                self.vertex(p, n, color);
            }
        }
    }

    /// A sphere, 8 stacks of 12 slices.
    fn sphere(&mut self, centre: Vec3, radius: f32, color: Rgba) {
        const STACKS: usize = 8;
        const SLICES: usize = 12;
        let color = linear(color);
        let normal = |stack: usize, slice: usize| {
            let polar = stack as f32 / STACKS as f32 * std::f32::consts::PI;
            let azimuth = slice as f32 / SLICES as f32 * std::f32::consts::TAU;
            Vec3::new(
                polar.sin() * azimuth.cos(),
                polar.sin() * azimuth.sin(),
                polar.cos(),
            )
        };
        for stack in 0..STACKS {
            for slice in 0..SLICES {
                let corners = [
                    normal(stack, slice),
                    normal(stack + 1, slice),
                    normal(stack + 1, slice + 1),
                    normal(stack, slice + 1),
                ];
                for index in [0, 1, 2, 0, 2, 3] {
                    let n = corners[index];
                    self.vertex(centre + n * radius, n, color);
                }
            }
        }
    }

    /// A flat band along `points` at height `z`, with round joins: `width_m` wide, or
    /// [`MIN_LINE_WIDTH_PX`] where that is wider (so its width changes along it).
    fn ribbon(
        &mut self,
        points: &[[f64; 2]],
        width_m: f64,
        pixels: &PixelScale,
        z: f64,
        color: Rgba,
    ) {
        let at = |p: [f64; 2]| Vec3::new(p[0] as f32, p[1] as f32, z as f32);
        let half = |p: [f64; 2]| {
            (pixels.at_least(width_m, MIN_LINE_WIDTH_PX, [p[0], p[1], z]) / 2.0) as f32
        };
        for pair in points.windows(2) {
            let (a, b) = (at(pair[0]), at(pair[1]));
            let along = (b - a).normalize_or_zero();
            let side = Vec3::new(-along.y, along.x, 0.0);
            let (side_a, side_b) = (side * half(pair[0]), side * half(pair[1]));
            self.quad(
                [a - side_a, b - side_b, b + side_b, a + side_a],
                Vec3::Z,
                color,
            );
        }
        for &p in points {
            self.disc(at(p), half(p), color);
        }
    }

    /// A flat disc of `radius` about `centre` facing `normal` (a cylinder's end).
    fn cap(&mut self, centre: Vec3, normal: Vec3, radius: f32, color: Rgba) {
        const SIDES: usize = 16;
        let (u, v) = normal.any_orthonormal_pair();
        let color = linear(color);
        let at = |k: usize| {
            let angle = k as f32 / SIDES as f32 * std::f32::consts::TAU;
            centre + (u * angle.cos() + v * angle.sin()) * radius
        };
        for k in 0..SIDES {
            // Counter-clockwise seen from the side `normal` points to.
            for p in [centre, at(k), at(k + 1)] {
                self.vertex(p, normal, color);
            }
        }
    }

    /// One URDF collision primitive placed in the world.
    fn part(&mut self, part: &PosedPart, color: Rgba) {
        let frame = part.world_from_shape;
        let centre = frame.translation.as_vec3();
        let along_z = |half_length: f64| {
            let a = frame.transform_point3(DVec3::new(0.0, 0.0, -half_length));
            let b = frame.transform_point3(DVec3::new(0.0, 0.0, half_length));
            (a.as_vec3(), b.as_vec3())
        };
        match part.shape {
            Shape::Box { size_m } => {
                let rotation = DQuat::from_mat3(&frame.matrix3).as_quat();
                let half = DVec3::from_array(size_m).as_vec3() / 2.0;
                self.cuboid(centre, half, rotation, color);
            }
            Shape::Cylinder { radius_m, length_m } => {
                let (a, b) = along_z(length_m / 2.0);
                self.tube(a, b, radius_m as f32, 16, color);
                let axis = (b - a).normalize_or_zero();
                self.cap(b, axis, radius_m as f32, color);
                self.cap(a, -axis, radius_m as f32, color);
            }
            Shape::Capsule { radius_m, length_m } => {
                let (a, b) = along_z(length_m / 2.0);
                self.tube(a, b, radius_m as f32, 16, color);
                self.sphere(a, radius_m as f32, color);
                self.sphere(b, radius_m as f32, color);
            }
            Shape::Sphere { radius_m } => self.sphere(centre, radius_m as f32, color),
        }
    }

    /// A robot read from a URDF: its links' collision primitives, the feet coloured by
    /// contact (a sphere at the foot centre where the foot link has none).
    fn urdf_robot(&mut self, pose: &RobotPose) {
        let foot_color = |leg: usize| {
            if pose.contact[leg] {
                FOOT_IN_CONTACT
            } else {
                FOOT_IN_SWING
            }
        };
        for part in &pose.parts {
            let color = match part.kind {
                PartKind::Body => BODY,
                PartKind::Leg => THIGH,
                PartKind::Foot(leg) => foot_color(leg),
            };
            self.part(part, color);
        }
        for (leg, &[_, _, foot]) in pose.legs_m.iter().enumerate() {
            let has_foot = pose.parts.iter().any(|p| p.kind == PartKind::Foot(leg));
            if !has_foot {
                self.sphere(v3(foot), pose.foot_radius_m as f32, foot_color(leg));
            }
        }
    }

    /// The robot: body box with a marker at its front, hip spheres, thigh and shank links,
    /// feet coloured by contact, and a marker on the ground under each foot in contact; a
    /// robot read from a URDF as its links' primitives ([`Self::urdf_robot`]).
    fn robot(&mut self, pose: &RobotPose) {
        if !pose.parts.is_empty() {
            self.urdf_robot(pose);
            self.contact_markers(pose);
            return;
        }
        let rotation = pose.rotation().as_quat();
        let body = v3(pose.body_m);
        let half = DVec3::from_array(pose.body_size_m).as_vec3() / 2.0;
        self.cuboid(body, half, rotation, BODY);
        let front = body + rotation * Vec3::new(half.x, 0.0, half.z * 0.5);
        self.cuboid(
            front,
            Vec3::new(0.01, half.y * 0.5, half.z * 0.3),
            rotation,
            BODY_FRONT,
        );
        for (leg, &[hip, knee, foot]) in pose.legs_m.iter().enumerate() {
            let (hip, knee, foot) = (v3(hip), v3(knee), v3(foot));
            self.sphere(hip, pose.hip_radius_m as f32, HIP);
            self.tube(hip, knee, pose.thigh_radius_m as f32, 12, THIGH);
            self.sphere(knee, pose.thigh_radius_m as f32, THIGH);
            self.tube(knee, foot, pose.shank_radius_m as f32, 12, SHANK);
            let in_contact = pose.contact[leg];
            let foot_color = if in_contact {
                FOOT_IN_CONTACT
            } else {
                FOOT_IN_SWING
            };
            self.sphere(foot, pose.foot_radius_m as f32, foot_color);
        }
        self.contact_markers(pose);
    }

    /// A marker on the ground under each foot in contact.
    fn contact_markers(&mut self, pose: &RobotPose) {
        for (leg, &[_, _, foot]) in pose.legs_m.iter().enumerate() {
            if pose.contact[leg] {
                let marker = Vec3::new(foot[0] as f32, foot[1] as f32, CONTACT_Z_M as f32);
                self.disc(marker, (pose.foot_radius_m * 3.0) as f32, CONTACT_MARKER);
            }
        }
    }
}

/// The whole scene as triangles, for a view with `pixels`.
pub fn build(scene: &Scene3d, pixels: &PixelScale) -> Mesh {
    let mut mesh = Mesh::default();
    let [x0, y0] = scene.origin_m;
    let [x1, y1] = [x0 + scene.size_m[0], y0 + scene.size_m[1]];
    let s = scene.cell_size_m;
    let margin = (GROUND_MARGIN_CELLS * s).max(1.0);
    mesh.ground_rect(
        [x0 - margin, y0 - margin],
        [x1 + margin, y1 + margin],
        -0.01,
        GROUND,
    );
    mesh.ground_rect([x0, y0], [x1, y1], 0.0, FLOOR);
    let line = (0.03 * s).clamp(0.005, 0.05);
    let [cols, rows] = scene.cells;
    let every = |n: usize| n.div_ceil(MAX_GRID_LINES).max(1);
    for col in (0..=cols).step_by(every(cols)) {
        let x = x0 + col as f64 * s;
        mesh.ground_rect(
            [x - line / 2.0, y0],
            [x + line / 2.0, y1],
            GRID_Z_M,
            GRID_LINE,
        );
    }
    for row in (0..=rows).step_by(every(rows)) {
        let y = y0 + row as f64 * s;
        mesh.ground_rect(
            [x0, y - line / 2.0],
            [x1, y + line / 2.0],
            GRID_Z_M,
            GRID_LINE,
        );
    }
    for (centre, color) in scene
        .endpoints_m
        .into_iter()
        .flat_map(|[start, goal]| [(start, START), (goal, GOAL)])
    {
        let radius = pixels.at_least(
            MARKER_RADIUS_CELLS * s,
            MIN_MARKER_RADIUS_PX,
            [centre[0], centre[1], MARKER_Z_M],
        );
        let at = Vec3::new(centre[0] as f32, centre[1] as f32, MARKER_Z_M as f32);
        mesh.disc(at, radius as f32, color);
    }
    let (path_color, path_width) = PathStyle::BestSoFar.stroke();
    mesh.ribbon(&scene.path_m, path_width * s, pixels, PATH_Z_M, path_color);
    mesh.casters_from = mesh.vertex_count();
    for obstacle in &scene.obstacles {
        let (lo, hi) = (v3(obstacle.min_m), v3(obstacle.max_m));
        mesh.cuboid((lo + hi) / 2.0, (hi - lo) / 2.0, Quat::IDENTITY, OBSTACLE);
    }
    for pair in scene.trail_m.windows(2) {
        let middle = (DVec3::from_array(pair[0]) + DVec3::from_array(pair[1])) / 2.0;
        let radius = pixels.at_least(TRAIL_RADIUS_M, MIN_LINE_WIDTH_PX / 2.0, middle.to_array());
        mesh.tube(v3(pair[0]), v3(pair[1]), radius as f32, 6, TRAIL);
    }
    if let Some(pose) = &scene.robot {
        mesh.robot(pose);
    }
    mesh
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::{Cell, GridMap};
    use crate::render::camera::Camera;

    /// The height of the views these tests look through, pixels.
    const VIEW_PX: [u32; 2] = [1280, 720];

    fn overview_pixels(scene: &Scene3d) -> (Camera, PixelScale) {
        let camera = Camera::overview(scene);
        (camera, camera.pixel_scale(scene, VIEW_PX[1]))
    }

    /// The vertices of `mesh` in `color`, world metres.
    fn vertices_in(mesh: &Mesh, color: Rgba) -> Vec<DVec3> {
        let color = linear(color);
        mesh.floats
            .chunks(FLOATS_PER_VERTEX)
            .filter(|v| v[6..10] == color)
            .map(|v| Vec3::new(v[0], v[1], v[2]).as_dvec3())
            .collect()
    }

    #[test]
    fn a_urdf_robot_is_drawn_as_its_links_and_not_as_our_body_and_legs() {
        let robot = crate::robot::ShippedRobot::find("go1")
            .unwrap()
            .load()
            .unwrap();
        let nominal =
            crate::robot::Leg::ALL.map(|leg| robot.leg_ik(leg, robot.nominal_foot_m(leg)).unwrap());
        let pose = RobotPose::new(&robot, [1.0, 2.0, 0.327], [0.0; 3], &nominal, [true; 4]);
        let mut scene = Scene3d::flat([1.0, 2.0], 4, 1.0);
        scene.robot = Some(pose.clone());
        let (_, pixels) = overview_pixels(&scene);
        let mesh = build(&scene, &pixels);
        // Our robot's hip spheres and shanks are not drawn; the Go1's trunk box is, where its
        // URDF puts it (0.3762 × 0.0935 × 0.114 m about the body frame).
        assert!(vertices_in(&mesh, HIP).is_empty());
        assert!(vertices_in(&mesh, SHANK).is_empty());
        let body = vertices_in(&mesh, BODY);
        assert!(!body.is_empty());
        let centre = DVec3::new(1.0, 2.0, 0.327);
        for corner in 0..8 {
            let sign = |bit: usize| if corner >> bit & 1 == 1 { 1.0 } else { -1.0 };
            let at = centre + DVec3::new(0.1881 * sign(0), 0.04675 * sign(1), 0.057 * sign(2));
            assert!(
                body.iter().any(|v| (*v - at).length() < 1e-4),
                "the trunk's corner {at}"
            );
        }
        // Each foot sphere in contact lies on its leg's foot centre.
        let feet = vertices_in(&mesh, FOOT_IN_CONTACT);
        for [_, _, foot] in pose.legs_m {
            let foot = DVec3::from_array(foot);
            let near = feet
                .iter()
                .filter(|v| (**v - foot).length() < 0.021)
                .count();
            assert!(near >= 96 * 6, "a sphere's triangles about {foot}: {near}");
        }
    }

    /// The start marker's centre and radius in `mesh` (its first vertex is the centre).
    fn start_marker(mesh: &Mesh) -> (DVec3, f64) {
        let disc = vertices_in(mesh, START);
        let centre = disc[0];
        let radius = disc
            .iter()
            .map(|p| (*p - centre).length())
            .fold(0.0, f64::max);
        (centre, radius)
    }

    /// How many pixels apart `a` and `b` appear through `camera`.
    fn apart_px(camera: &Camera, scene: &Scene3d, a: DVec3, b: DVec3) -> f64 {
        let aspect = f64::from(VIEW_PX[0]) / f64::from(VIEW_PX[1]);
        let clip = camera.view_proj(scene, aspect);
        let screen = |p: DVec3| {
            let ndc = clip.project_point3(p.as_vec3()).as_dvec3();
            glam::DVec2::new(
                ndc.x * f64::from(VIEW_PX[0]) / 2.0,
                ndc.y * f64::from(VIEW_PX[1]) / 2.0,
            )
        };
        (screen(a) - screen(b)).length()
    }

    #[test]
    fn markers_and_lines_keep_a_few_pixels_on_a_large_map() {
        let mut map = GridMap::new("depot", 604, 307).unwrap();
        map.set_cell_size_m(0.05).unwrap();
        map.set_start(Cell::new(0, 306)).unwrap();
        let path = [Cell::new(0, 306), Cell::new(603, 306)];
        let scene = Scene3d::new(&map, &path);
        let (camera, pixels) = overview_pixels(&scene);
        let mesh = build(&scene, &pixels);
        let (centre, radius) = start_marker(&mesh);
        // 0.36 cells would be 1.8 cm, about a third of a pixel from 45 m away.
        assert!(radius > 10.0 * MARKER_RADIUS_CELLS * 0.05, "{radius}");
        // Across the view, the marker is at least its floor wide in pixels.
        let (eye, _) = camera.eye_and_target(&scene);
        let across = (centre - eye).cross(DVec3::Z).normalize() * radius;
        let diameter_px = apart_px(&camera, &scene, centre - across, centre + across);
        assert!(
            diameter_px >= 2.0 * MIN_MARKER_RADIUS_PX - 1e-3,
            "{diameter_px} px"
        );
        // The path is two pixels wide at both ends seen square-on (at least one seen 40° up,
        // across it); without the floor it would be a fifth of a pixel.
        let ribbon = vertices_in(&mesh, PathStyle::BestSoFar.stroke().0);
        let half_width_at = |x: f64| {
            ribbon
                .iter()
                .filter(|p| (p.x - x).abs() < 1e-3)
                .map(|p| (p.y - centre.y).abs())
                .fold(0.0, f64::max)
        };
        let (near, far) = (half_width_at(0.025), half_width_at(30.175));
        for (x, half) in [(0.025, near), (30.175, far)] {
            let a = DVec3::new(x, centre.y - half, PATH_Z_M);
            let b = DVec3::new(x, centre.y + half, PATH_Z_M);
            let px = apart_px(&camera, &scene, a, b);
            assert!(px >= 0.5 * MIN_LINE_WIDTH_PX, "{px} px at x = {x}");
        }
    }

    #[test]
    fn on_a_small_map_markers_and_the_path_keep_their_size_in_cells() {
        let map = GridMap::new("t", 20, 20).unwrap();
        let scene = Scene3d::new(&map, &[Cell::new(0, 0), Cell::new(19, 0)]);
        let (_, pixels) = overview_pixels(&scene);
        let (_, radius) = start_marker(&build(&scene, &pixels));
        assert!((radius - MARKER_RADIUS_CELLS).abs() < 1e-6, "{radius}");
        let with_floor = pixels.at_least(0.22, MIN_LINE_WIDTH_PX, [20.0, 20.0, 0.0]);
        assert_eq!(with_floor, 0.22, "the path is far wider than two pixels");
    }

    #[test]
    fn ground_first_then_casters_and_whole_triangles() {
        let mut map = GridMap::new("t", 3, 3).unwrap();
        map.set_blocked(Cell::new(1, 1), true);
        let scene = Scene3d::new(&map, &[Cell::new(0, 0), Cell::new(0, 2)]);
        let mesh = build(&scene, &overview_pixels(&scene).1);
        assert_eq!(mesh.floats.len() % (3 * FLOATS_PER_VERTEX), 0);
        // One box of 12 triangles casts shadows.
        assert_eq!(mesh.vertex_count() - mesh.casters_from, 36);
        assert!(mesh.floats.iter().all(|f| f.is_finite()));
    }

    #[test]
    fn srgb_colours_become_linear() {
        assert_eq!(linear([255, 0, 255, 255]), [1.0, 0.0, 1.0, 1.0]);
        assert!((linear([188, 188, 188, 255])[0] - 0.5).abs() < 0.01);
    }
}

//! Naming the objects of a scene.

/// Which object of a [`crate::scene::Scene`] a surface belongs to: what a ray leaves and what a
/// hit finds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ObjectId {
    /// Index into `Scene::spheres`.
    Sphere(u32),
    /// Index into `Scene::planes`.
    Plane(u32),
}

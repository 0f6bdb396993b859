//! How a pixel's ray tree is printed: one JSON object (`--explain X,Y --json`), or one ray a
//! line, indented by depth (`--explain X,Y`, and a click in the window).

use std::fmt::{self, Write as _};

use glam::Vec3;
use serde_json::{Value, json};

use super::{Explanation, Node, Reached};
use crate::object::ObjectId;
use crate::watch::NotCast;

impl Explanation {
    /// The tree as one JSON object: `pixel`, `value` and `tree`, each node with `kind`,
    /// `depth`, `radiance`, `weight`, `contribution`, `own`, `children` and what it met.
    pub fn to_json(&self) -> Value {
        json!({
            "pixel": [self.pixel.0, self.pixel.1],
            "value": vector(self.value),
            "tree": self.tree.to_json(),
        })
    }
}

impl Node {
    /// What the ray brought back, per channel: its contribution over its weight, `None`
    /// where its weight is zero (whatever came back adds nothing).
    pub fn radiance(&self) -> Option<[Option<f32>; 3]> {
        let (weight, contribution) = (self.weight?, self.contribution?);
        Some(std::array::from_fn(|i| {
            (weight[i] != 0.0).then(|| contribution[i] / weight[i])
        }))
    }

    /// Every node of the subtree, this one first.
    pub fn walk(&self) -> Vec<&Node> {
        let mut nodes = vec![self];
        for child in &self.children {
            nodes.extend(child.walk());
        }
        nodes
    }

    fn to_json(&self) -> Value {
        let mut object = json!({
            "kind": self.kind.name(),
            "depth": self.depth,
            "origin": vector(self.origin),
            "direction": vector(self.direction),
            "radiance": self.radiance().map(|r| r.to_vec()),
            "weight": self.weight.map(vector),
            "contribution": self.contribution.map(vector),
            "own": vector(self.own),
            "total_internal_reflection": self.total_internal_reflection,
            "ended": self.ended(),
            "children": self.children.iter().map(Node::to_json).collect::<Vec<_>>(),
        });
        let fields = object.as_object_mut().expect("built as an object");
        match &self.reached {
            Reached::Surface(s) => {
                fields.insert(
                    "hit".into(),
                    json!({
                        "object": object_name(s.object),
                        "material": s.material,
                        "material_kind": s.material_kind,
                        "distance": s.distance,
                        "point": vector(s.point),
                        "face": if s.front_face { "front" } else { "back" },
                        "angle_degrees": s.angle_degrees,
                        "ior_before": s.ior_before,
                        "ior_after": s.ior_after,
                    }),
                );
            }
            Reached::Light { light, through } => {
                fields.insert(
                    "light".into(),
                    json!({ "index": light, "through": vector(*through) }),
                );
            }
            Reached::Background | Reached::NotCast(_) => {}
        }
        if let Some(f) = &self.fresnel {
            fields.insert(
                "fresnel".into(),
                json!({ "model": f.model, "r": f.r, "t": f.t }),
            );
        }
        object
    }

    /// Why the branch ends here, if it does.
    pub fn ended(&self) -> Option<&'static str> {
        match &self.reached {
            Reached::Background => Some("escaped: sees the background"),
            Reached::Light { .. } => Some("a shadow ray: it asks whether the light is in view"),
            Reached::NotCast(NotCast::OutOfDepth) => Some("not cast: past the depth limit"),
            Reached::NotCast(NotCast::BelowMinWeight) => {
                Some("not cast: its branch weighs less than --min-weight")
            }
            Reached::Surface(s) if s.material_kind == "diffuse" => {
                Some("a matte surface: lit by the lights it sees, no further bounce")
            }
            Reached::Surface(_) if self.children.is_empty() => {
                Some("nothing traced on from here (a depth limit, or the switches)")
            }
            Reached::Surface(_) => None,
        }
    }
}

fn vector(v: Vec3) -> Value {
    json!([v.x, v.y, v.z])
}

fn object_name(object: ObjectId) -> String {
    match object {
        ObjectId::Sphere(i) => format!("sphere {i}"),
        ObjectId::Plane(i) => format!("plane {i}"),
    }
}

/// The tree, indented, one ray a line.
impl fmt::Display for Explanation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "pixel {},{}: linear radiance {} (one sample, at the pixel's centre)",
            self.pixel.0,
            self.pixel.1,
            triple(self.value)
        )?;
        writeln!(
            f,
            "each ray: what it met; the weight it carries to the pixel; what it brought back; \
             what that adds to the pixel"
        )?;
        write_node(f, &self.tree, 0)
    }
}

fn write_node(f: &mut fmt::Formatter<'_>, node: &Node, indent: usize) -> fmt::Result {
    let mut line = format!("{:indent$}{} d{}: ", "", node.kind.name(), node.depth);
    match &node.reached {
        Reached::Surface(s) => {
            let _ = write!(
                line,
                "{} \"{}\" ({}), {} face at {:.1}°",
                object_name(s.object),
                s.material,
                s.material_kind,
                if s.front_face { "front" } else { "back" },
                s.angle_degrees
            );
            if s.ior_before != s.ior_after {
                let _ = write!(line, ", n {:.3} -> {:.3}", s.ior_before, s.ior_after);
            } else if s.ior_before != 1.0 {
                let _ = write!(line, ", in n {:.3}", s.ior_before);
            }
        }
        Reached::Background => line.push_str("the background"),
        Reached::Light { light, through } => {
            let light = light.map_or("a light".to_string(), |i| format!("light {i}"));
            let _ = write!(line, "towards {light}, lets through {}", triple(*through));
        }
        Reached::NotCast(_) => {}
    }
    if let Some(fresnel) = &node.fresnel {
        let _ = write!(
            line,
            "; R {} T {} ({})",
            number(fresnel.r),
            number(fresnel.t),
            fresnel.model
        );
    } else if node.total_internal_reflection {
        line.push_str("; total internal reflection");
    }
    if let (Some(weight), Some(contribution)) = (node.weight, node.contribution) {
        let radiance = node.radiance().unwrap_or([None; 3]);
        let brought: Vec<String> = radiance
            .iter()
            .map(|c| c.map_or("-".to_string(), number))
            .collect();
        let _ = write!(
            line,
            "; weight {}; brought [{}]; adds {}",
            triple(weight),
            brought.join(", "),
            triple(contribution)
        );
    }
    // Rounding leaves a residue of about 1e-7 where a node adds nothing itself.
    if node.own.abs().max_element() > 1e-6 && !node.children.is_empty() {
        let _ = write!(line, " (itself {})", triple(node.own));
    }
    if let Some(why) = node.ended() {
        let _ = write!(line, "; {why}");
    }
    writeln!(f, "{line}")?;
    for child in &node.children {
        write_node(f, child, indent + 2)?;
    }
    Ok(())
}

fn triple(v: Vec3) -> String {
    format!("[{}, {}, {}]", number(v.x), number(v.y), number(v.z))
}

/// Four decimals, or four significant digits for what they would show as zero.
fn number(v: f32) -> String {
    if v == 0.0 || (1e-2..1e4).contains(&v.abs()) || !v.is_finite() {
        format!("{v:.4}")
    } else {
        format!("{v:.3e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::explain::{FresnelAt, Surface};
    use crate::material::MaterialId;
    use crate::ray::RayKind;

    fn glass(ior_before: f32, ior_after: f32) -> Reached {
        Reached::Surface(Surface {
            object: ObjectId::Sphere(1),
            material_id: MaterialId(0),
            material: "glass".to_string(),
            material_kind: "dielectric",
            distance: 2.0,
            point: Vec3::ZERO,
            local: Vec3::ZERO,
            front_face: true,
            angle_degrees: 30.0,
            ior_before,
            ior_after,
        })
    }

    fn node(kind: RayKind, depth: u32, reached: Reached, children: Vec<Node>) -> Node {
        Node {
            kind,
            depth,
            origin: Vec3::ZERO,
            direction: Vec3::Z,
            reached,
            weight: Some(Vec3::splat(0.5)),
            contribution: Some(Vec3::splat(0.25)),
            own: Vec3::ZERO,
            fresnel: None,
            total_internal_reflection: false,
            children,
        }
    }

    /// The line `write_node` gives `node` alone, at depth 0.
    fn line(node: &Node) -> String {
        let why = Explanation {
            pixel: (0, 0),
            value: Vec3::ZERO,
            tree: node.clone(),
        };
        why.to_string().lines().nth(2).unwrap().to_string()
    }

    #[test]
    fn a_surface_line_says_the_indices_on_both_sides_or_the_one_it_is_in() {
        let crossing = line(&node(RayKind::Camera, 0, glass(1.0, 1.5), vec![]));
        assert!(crossing.contains(", n 1.000 -> 1.500"), "{crossing}");
        let within = line(&node(RayKind::Camera, 0, glass(1.333, 1.333), vec![]));
        assert!(
            within.contains(", in n 1.333") && !within.contains("->"),
            "{within}"
        );
        let in_vacuum = line(&node(RayKind::Camera, 0, glass(1.0, 1.0), vec![]));
        assert!(!in_vacuum.contains(" n "), "{in_vacuum}");
    }

    #[test]
    fn a_line_says_fresnel_or_tir_and_its_own_light_only_where_it_has_some() {
        let leaf = node(RayKind::Reflection, 1, Reached::Background, vec![]);
        let mut parent = node(RayKind::Camera, 0, glass(1.0, 1.5), vec![leaf.clone()]);
        parent.fresnel = Some(FresnelAt {
            r: 0.25,
            t: 0.75,
            model: "exact",
        });
        let text = line(&parent);
        assert!(text.contains("; R 0.2500 T 0.7500 (exact)"), "{text}");
        assert!(!text.contains("itself"), "no light of its own: {text}");
        assert!(
            !text.contains("nothing traced on"),
            "it has children: {text}"
        );
        parent.own = Vec3::splat(0.125);
        let text = line(&parent);
        assert!(
            text.contains(" (itself [0.1250, 0.1250, 0.1250])"),
            "{text}"
        );
        let mut lone = parent.clone();
        lone.children.clear();
        let text = line(&lone);
        assert!(
            !text.contains("itself"),
            "a leaf's light is all its own: {text}"
        );
        assert!(text.ends_with("; nothing traced on from here (a depth limit, or the switches)"));
        lone.fresnel = None;
        lone.total_internal_reflection = true;
        assert!(line(&lone).contains("; total internal reflection"));
    }

    #[test]
    fn numbers_keep_four_digits_however_small() {
        assert_eq!(number(0.0), "0.0000");
        assert_eq!(number(0.5), "0.5000");
        assert_eq!(number(0.01), "0.0100");
        assert_eq!(number(0.00123), "1.230e-3");
        assert_eq!(number(12345.0), "1.234e4");
        assert_eq!(number(9999.0), "9999.0000");
        assert_eq!(number(f32::NAN), "NaN");
    }
}

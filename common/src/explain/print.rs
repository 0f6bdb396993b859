//! How a pixel's ray tree is printed: one JSON object (`--explain X,Y --json`), or one ray a
//! line, indented by depth (`--explain X,Y`, and a click in the window).

use std::fmt::{self, Write as _};

use glam::Vec3;
use serde_json::{Value, json};

use super::{Explanation, Node, Reached};
use crate::console::printable;
use crate::object::ObjectId;
use crate::watch::NotCast;

impl Explanation {
    /// The tree as one JSON object: `pixel`, `value` and `tree`, each node with `kind`,
    /// `depth`, `radiance`, `weight`, `contribution`, `own`, `children` and what it met.
    /// Material names are the scene's own text, kept as they are.
    pub fn to_json(&self) -> Value {
        let mut object = json!({
            "pixel": [self.pixel.0, self.pixel.1],
            "value": vector(self.value),
        });
        object
            .as_object_mut()
            .expect("built as an object")
            .insert("tree".into(), self.tree.to_json());
        object
    }

    /// [`Explanation::to_json`] as one line of JSON text for a terminal (`--explain X,Y
    /// --json`): every control character in it escaped, `\u009b` as `\u001b` is, so that
    /// none reaches the terminal raw and the text parses back to the same names.
    pub fn to_json_line(&self) -> String {
        crate::console::json_text(&self.to_json().to_string())
    }
}

impl Node {
    /// What the ray brought back, per channel: its contribution over its weight, `None`
    /// where its weight is zero (whatever came back adds nothing).
    pub fn radiance(&self) -> [Option<f32>; 3] {
        let (weight, contribution) = (self.weight, self.contribution);
        std::array::from_fn(|i| (weight[i] != 0.0).then(|| contribution[i] / weight[i]))
    }

    /// Every node of the subtree, this one first.
    pub fn walk(&self) -> Vec<&Node> {
        let mut nodes = Vec::new();
        let mut to_visit = vec![self];
        while let Some(node) = to_visit.pop() {
            nodes.push(node);
            to_visit.extend(node.children.iter().rev());
        }
        nodes
    }

    fn to_json(&self) -> Value {
        let mut object = json!({
            "kind": self.kind.name(),
            "depth": self.depth,
            "origin": vector(self.origin),
            "direction": vector(self.direction),
            "radiance": self.radiance().to_vec(),
            "weight": vector(self.weight),
            "contribution": vector(self.contribution),
            "own": vector(self.own),
            "total_internal_reflection": self.total_internal_reflection,
            "ended": self.ended(),
        });
        let fields = object.as_object_mut().expect("built as an object");
        // Put in as built: `json!` would copy each subtree again at every level above it.
        let children = self.children.iter().map(Node::to_json).collect();
        fields.insert("children".into(), Value::Array(children));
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
            Reached::NotCast(NotCast::ZeroWeight) => {
                Some("not cast: weighed by 0, it could add nothing")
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

/// The tree, indented, one ray a line, short enough for a terminal: R and T to three
/// significant digits, light and weights to two, one number where the three channels print
/// alike, and a ray's own light only (every digit,
/// and what each branch adds in all, is in [`Explanation::to_json`]).
impl fmt::Display for Explanation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "pixel {},{}: linear radiance [{}, {}, {}] (one sample, at the pixel's centre)",
            self.pixel.0,
            self.pixel.1,
            number(self.value.x),
            number(self.value.y),
            number(self.value.z)
        )?;
        writeln!(
            f,
            "each ray: what it met; w: the weight it carries to the pixel; \
             adds, itself: its own light"
        )?;
        write_node(f, &self.tree, 0)
    }
}

fn write_node(f: &mut fmt::Formatter<'_>, node: &Node, indent: usize) -> fmt::Result {
    // Deeper than [`MAX_INDENT`] allows, rays line up and their `dN` says the depth: a tree
    // of 63 bounces still fits a terminal of 100 columns.
    let shown = indent.min(MAX_INDENT);
    let mut line = format!("{:shown$}{} d{}: ", "", node.kind.name(), node.depth);
    match &node.reached {
        Reached::Surface(s) => {
            let matte = if s.material_kind == "diffuse" {
                " (matte)"
            } else {
                ""
            };
            let face = if s.front_face { "front" } else { "back" };
            // The scene's own text: no control character in it reaches the terminal raw.
            let _ = write!(
                line,
                "\"{}\"{matte} {face} {:.1}°",
                printable(&s.material),
                s.angle_degrees
            );
            if s.ior_before != s.ior_after {
                let _ = write!(line, ", n {} -> {}", ior(s.ior_before), ior(s.ior_after));
            } else if s.ior_before != 1.0 {
                let _ = write!(line, ", in n {}", ior(s.ior_before));
            }
        }
        Reached::Background => line.push_str("the background"),
        Reached::Light { light, through } => {
            let light = light.map_or("a light".to_string(), |i| format!("light {i}"));
            let through = match *through {
                Vec3::ONE => "clear".to_string(),
                Vec3::ZERO => "blocked".to_string(),
                partly => format!("dimmed to {}", channels(partly)),
            };
            let _ = write!(line, "{light}, {through}");
        }
        Reached::NotCast(NotCast::OutOfDepth) => line.push_str("not cast (depth)"),
        Reached::NotCast(NotCast::BelowMinWeight) => line.push_str("not cast (min weight)"),
        Reached::NotCast(NotCast::ZeroWeight) => line.push_str("not cast (weight 0)"),
    }
    match &node.fresnel {
        Some(fresnel) if fresnel.model == "total internal reflection" => {
            line.push_str("; R 1 T 0 TIR");
        }
        Some(fresnel) => {
            let (r, t) = (significant(fresnel.r, 3), significant(fresnel.t, 3));
            let _ = write!(line, "; R {r} T {t} {}", fresnel.model);
        }
        None if node.total_internal_reflection => line.push_str("; TIR"),
        None => {}
    }
    let _ = write!(line, "; w {}", channels(node.weight));
    if node.children.is_empty() {
        // What the lesson gave a ray it did not cast; what the others brought back is the
        // scene's own light, in the JSON.
        // (A ray of weight 0 brought nothing: what it found is not asked.)
        if let Reached::NotCast(NotCast::OutOfDepth | NotCast::BelowMinWeight) = node.reached {
            let brought = node.radiance().map(|c| c.unwrap_or(f32::NAN));
            let _ = write!(line, "; brought {}", channels(Vec3::from(brought)));
        }
        let _ = write!(line, "; adds {}", channels(node.contribution));
    } else if node.own.abs().max_element() > 1e-6 {
        // (Rounding leaves a residue of about 1e-7 where a ray adds nothing itself.)
        let _ = write!(line, "; itself {}", channels(node.own));
    }
    if let Reached::Surface(s) = &node.reached
        && node.children.is_empty()
        && s.material_kind != "diffuse"
    {
        line.push_str("; stops here");
    }
    writeln!(f, "{line}")?;
    for child in &node.children {
        write_node(f, child, indent + 2)?;
    }
    Ok(())
}

/// The deepest indentation of the printed tree, in columns: six levels of two, so that a
/// ray as deep as lesson 06 goes, with its three channels, fits 100 columns.
pub const MAX_INDENT: usize = 12;

/// An index of refraction: three decimals, less any trailing zeros (`1`, `1.52`, `1.333`).
fn ior(n: f32) -> String {
    trimmed(format!("{n:.3}"))
}

/// `v`'s three channels, to two significant digits: one number where they print alike; below
/// 0.01, with the power of ten of the largest written once (`[1.2 3.4 5.6]e-5`).
fn channels(v: Vec3) -> String {
    let [x, y, z] = v.to_array().map(|c| significant(c, 2));
    if x == y && y == z {
        return x;
    }
    let largest = v.abs().max_element();
    if largest > 0.0 && largest < 1e-2 {
        let exponent = largest.log10().floor() as i32;
        let [x, y, z] = (v / 10f32.powi(exponent))
            .to_array()
            .map(|c| significant(c, 2));
        return format!("[{x} {y} {z}]e{exponent}");
    }
    format!("[{x} {y} {z}]")
}

/// `v` to `digits` significant digits, less any trailing zeros; with a power of ten below
/// 0.01.
fn significant(v: f32, digits: usize) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    if v.abs() < 1e-2 {
        let text = format!("{v:.*e}", digits - 1);
        let (mantissa, exponent) = text.split_once('e').expect("an exponent");
        return format!("{}e{exponent}", trimmed(mantissa.to_string()));
    }
    let decimals = (digits as i32 - 1 - v.abs().log10().floor() as i32).max(0) as usize;
    trimmed(format!("{v:.decimals$}"))
}

/// `text`, a decimal, less its trailing zeros after the point (and the point, if that is all).
fn trimmed(text: String) -> String {
    if !text.contains('.') {
        return text;
    }
    text.trim_end_matches('0').trim_end_matches('.').to_string()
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
            tint_before: Vec3::ONE,
        })
    }

    fn node(kind: RayKind, depth: u32, reached: Reached, children: Vec<Node>) -> Node {
        Node {
            kind,
            depth,
            origin: Vec3::ZERO,
            direction: Vec3::Z,
            reached,
            weight: Vec3::splat(0.5),
            contribution: Vec3::splat(0.25),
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
            measuring: crate::explain::Measuring {
                queries: 1,
                estimated_rays: 1,
                rays_cast: 1,
            },
        };
        why.to_string().lines().nth(2).unwrap().to_string()
    }

    #[test]
    fn a_surface_line_says_the_indices_on_both_sides_or_the_one_it_is_in() {
        let crossing = line(&node(RayKind::Camera, 0, glass(1.0, 1.5), vec![]));
        assert!(crossing.contains(", n 1 -> 1.5;"), "{crossing}");
        let within = line(&node(RayKind::Camera, 0, glass(1.333, 1.333), vec![]));
        assert!(
            within.contains(", in n 1.333;") && !within.contains("->"),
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
        assert!(text.ends_with("; R 0.25 T 0.75 exact; w 0.5"), "{text}");
        assert!(!text.contains("itself"), "no light of its own: {text}");
        parent.own = Vec3::new(0.25, 0.25, 0.5);
        let text = line(&parent);
        assert!(text.ends_with("; w 0.5; itself [0.25 0.25 0.5]"), "{text}");
        let mut lone = parent.clone();
        lone.children.clear();
        let text = line(&lone);
        assert!(
            !text.contains("itself"),
            "a leaf's light is all its own: {text}"
        );
        assert!(text.ends_with("; w 0.5; adds 0.25; stops here"), "{text}");
        lone.fresnel = None;
        lone.total_internal_reflection = true;
        assert!(line(&lone).contains("; TIR; w"));
        lone.fresnel = Some(FresnelAt {
            r: 1.0,
            t: 0.0,
            model: "total internal reflection",
        });
        let text = line(&lone);
        assert!(text.contains("; R 1 T 0 TIR; w"), "{text}");
        assert_eq!(text.matches("TIR").count(), 1, "{text}");
    }

    #[test]
    fn a_tree_line_keeps_few_digits_and_one_number_for_three_alike() {
        let three = |v| significant(v, 3);
        assert_eq!(three(0.0), "0");
        assert_eq!(three(1.0), "1");
        assert_eq!(three(0.14063), "0.141");
        assert_eq!(three(0.024812), "0.0248");
        assert_eq!(three(0.010004), "0.01");
        assert_eq!(three(0.0010004), "1e-3");
        assert_eq!(three(7.503e-7), "7.5e-7");
        assert_eq!(three(12.345), "12.3");
        assert_eq!(three(12345.0), "12345");
        assert_eq!(three(-0.5), "-0.5");
        assert_eq!(three(f32::NAN), "NaN");
        assert_eq!(significant(0.14063, 2), "0.14");
        assert_eq!(significant(9.46e-4, 2), "9.5e-4");
        assert_eq!(channels(Vec3::splat(0.25)), "0.25");
        assert_eq!(channels(Vec3::new(0.25, 0.25, 0.2501)), "0.25");
        assert_eq!(channels(Vec3::new(0.25, 0.5, 1.0)), "[0.25 0.5 1]");
        assert_eq!(
            channels(Vec3::new(0.1298, 0.1858, 0.3181)),
            "[0.13 0.19 0.32]"
        );
        assert_eq!(
            channels(Vec3::new(1.2e-5, 3.4e-5, 5.6e-5)),
            "[1.2 3.4 5.6]e-5"
        );
        assert_eq!(channels(Vec3::new(0.0, 1e-3, 5e-3)), "[0 1 5]e-3");
        assert_eq!(ior(1.0), "1");
        assert_eq!(ior(2.42), "2.42");
        assert_eq!(ior(1.333), "1.333");
    }

    #[test]
    fn a_shadow_ray_says_whether_its_light_is_clear_blocked_or_dimmed() {
        let shadow = |through| {
            let reached = Reached::Light {
                light: Some(0),
                through,
            };
            line(&node(RayKind::Shadow, 0, reached, vec![]))
        };
        assert_eq!(
            shadow(Vec3::ONE),
            "shadow d0: light 0, clear; w 0.5; adds 0.25"
        );
        assert!(shadow(Vec3::ZERO).starts_with("shadow d0: light 0, blocked;"));
        let dimmed = shadow(Vec3::new(0.5, 0.5, 0.25));
        assert!(dimmed.starts_with("shadow d0: light 0, dimmed to [0.5 0.5 0.25];"));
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

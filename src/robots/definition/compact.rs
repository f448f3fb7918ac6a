//! [`RobotDefinition`]'s one-line form for a link (`#def=…`; the module docs of [`super`] give
//! the fields): names percent-encoded, numbers in shortest round-trip form.

use nalgebra::Matrix4;
use serde_json::{Map, Value};

use super::json::number;
use super::{DefinitionError, RobotDefinition, ScrewFrame, TwistOrder, dh_convention_name, invalid};
use crate::kinematics::chain::JointKind;
/// Percent-encodes a name for the compact form (letters, digits, `-`, `_` and `.` stay).
fn encode_name(text: &str) -> String {
    let mut out = String::new();
    for b in text.bytes() {
        match b {
            b'A'..=b'Z' | b'a'..=b'z' | b'0'..=b'9' | b'-' | b'_' | b'.' => out.push(char::from(b)),
            _ => out.push_str(&format!("%{b:02X}")),
        }
    }
    out
}

fn decode_name(text: &str) -> String {
    let bytes = text.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        match (bytes[i], text.get(i + 1..i + 3).and_then(|h| u8::from_str_radix(h, 16).ok())) {
            (b'%', Some(b)) => {
                out.push(b);
                i += 3;
            }
            (b, _) => {
                out.push(b);
                i += 1;
            }
        }
    }
    String::from_utf8_lossy(&out).into_owned()
}

fn numbers_text(values: &[f64]) -> String {
    values.iter().map(|x| format!("{x:?}")).collect::<Vec<_>>().join(",")
}

fn matrix_values(m: &Matrix4<f64>) -> Vec<f64> {
    (0..4).flat_map(|r| (0..4).map(move |c| m[(r, c)])).collect()
}

impl RobotDefinition {
    /// The one-line form that carries the definition in a link (module docs).
    pub fn to_compact(&self) -> String {
        let letter_and_name = |letter: &str, name: &Option<String>| match name {
            Some(n) => format!("{letter}~{}", encode_name(n)),
            None => letter.to_owned(),
        };
        let mut parts: Vec<String> = Vec::new();
        match self {
            RobotDefinition::Dh(d) => {
                parts.extend(["dh".to_owned(), dh_convention_name(d.convention).to_owned(), encode_name(&d.name)]);
                for j in &d.joints {
                    let letter = if j.kind == JointKind::Revolute { "r" } else { "p" };
                    let mut values = vec![j.a, j.alpha, j.fixed, j.offset];
                    if let Some((lo, hi)) = j.limits {
                        values.extend([lo, hi]);
                    }
                    parts.push(format!("{},{}", letter_and_name(letter, &j.name), numbers_text(&values)));
                }
                if let Some(base) = &d.base {
                    parts.push(format!("base,{}", numbers_text(&matrix_values(base))));
                }
                if let Some(tool) = &d.tool {
                    parts.push(format!("tool,{}", numbers_text(&matrix_values(tool))));
                }
            }
            RobotDefinition::Poe(p) => {
                let frame = if p.frame == ScrewFrame::Space { "space" } else { "body" };
                let order = if p.order == TwistOrder::Vw { "vw" } else { "wv" };
                parts.extend(["poe".to_owned(), frame.to_owned(), order.to_owned(), encode_name(&p.name)]);
                parts.push(format!("home,{}", numbers_text(&matrix_values(&p.home))));
                for (i, screw) in p.screws.iter().enumerate() {
                    let mut values = screw.to_vec();
                    if let Some(limits) = &p.limits {
                        values.extend([limits[i].0, limits[i].1]);
                    }
                    let name = p.joint_names.as_ref().map(|n| n[i].clone());
                    parts.push(format!("{},{}", letter_and_name("s", &name), numbers_text(&values)));
                }
            }
        }
        parts.join(";")
    }

    /// Reads the one-line form ([`RobotDefinition::to_compact`]); the result is checked like a
    /// JSON file.
    pub fn from_compact(text: &str) -> Result<Self, DefinitionError> {
        let parts: Vec<&str> = text.split(';').map(str::trim).filter(|p| !p.is_empty()).collect();
        let numbers = |fields: &[&str], path: &str| -> Result<Vec<f64>, DefinitionError> {
            fields
                .iter()
                .enumerate()
                .map(|(k, t)| number(&Value::String((*t).to_owned()), &format!("{path}[{k}]")))
                .collect()
        };
        let matrix = |fields: &[&str], path: &str| -> Result<Value, DefinitionError> {
            let v = numbers(fields, path)?;
            if v.len() != 16 {
                return Err(invalid(path, format!("expected 16 numbers (4 rows of 4), got {}", v.len())));
            }
            Ok(Value::from(v.chunks(4).map(<[f64]>::to_vec).collect::<Vec<_>>()))
        };
        let split_letter = |head: &str| -> (String, Option<String>) {
            match head.split_once('~') {
                Some((letter, name)) => (letter.to_owned(), Some(decode_name(name))),
                None => (head.to_owned(), None),
            }
        };
        let mut json = Map::new();
        match parts.first().copied() {
            Some("dh") => {
                let [_, convention, name, rows @ ..] = parts.as_slice() else {
                    return Err(invalid("def", "expected dh;CONVENTION;NAME;ROWS…"));
                };
                json.insert("convention".into(), (*convention).into());
                json.insert("name".into(), decode_name(name).into());
                let mut joints = Vec::new();
                for row in rows {
                    let fields: Vec<&str> = row.split(',').collect();
                    let (letter, joint_name) = split_letter(fields[0]);
                    if letter == "base" || letter == "tool" {
                        json.insert(letter.clone(), matrix(&fields[1..], &letter)?);
                        continue;
                    }
                    let path = format!("joints[{}]", joints.len());
                    let (kind, fixed) = match letter.as_str() {
                        "r" => ("revolute", "d"),
                        "p" => ("prismatic", "theta"),
                        _ => return Err(invalid(&path, format!("'{letter}' is not r (revolute) or p (prismatic)"))),
                    };
                    let v = numbers(&fields[1..], &path)?;
                    if v.len() != 4 && v.len() != 6 {
                        return Err(invalid(
                            &path,
                            format!("expected a, alpha, {fixed}, offset[, lo, hi], got {} numbers", v.len()),
                        ));
                    }
                    let mut joint = Map::new();
                    if let Some(n) = joint_name {
                        joint.insert("name".into(), n.into());
                    }
                    joint.insert("type".into(), kind.into());
                    joint.insert("a".into(), v[0].into());
                    joint.insert("alpha".into(), v[1].into());
                    joint.insert(fixed.into(), v[2].into());
                    joint.insert("offset".into(), v[3].into());
                    if v.len() == 6 {
                        joint.insert("limits".into(), vec![v[4], v[5]].into());
                    }
                    joints.push(Value::Object(joint));
                }
                json.insert("joints".into(), joints.into());
            }
            Some("poe") => {
                let [_, frame, order, name, rows @ ..] = parts.as_slice() else {
                    return Err(invalid("def", "expected poe;FRAME;ORDER;NAME;home,…;s,…"));
                };
                json.insert("frame".into(), (*frame).into());
                json.insert("order".into(), (*order).into());
                json.insert("name".into(), decode_name(name).into());
                let (mut screws, mut limits, mut names) = (Vec::new(), Vec::new(), Vec::new());
                for row in rows {
                    let fields: Vec<&str> = row.split(',').collect();
                    let (letter, joint_name) = split_letter(fields[0]);
                    if letter == "home" {
                        json.insert("home".into(), matrix(&fields[1..], "home")?);
                        continue;
                    }
                    let path = format!("screws[{}]", screws.len());
                    if letter != "s" {
                        return Err(invalid(&path, format!("'{letter}' is not s (a screw) or home")));
                    }
                    let v = numbers(&fields[1..], &path)?;
                    if v.len() != 6 && v.len() != 8 {
                        return Err(invalid(&path, format!("expected 6 numbers[, lo, hi], got {}", v.len())));
                    }
                    screws.push(Value::from(v[..6].to_vec()));
                    if v.len() == 8 {
                        limits.push(Value::from(vec![v[6], v[7]]));
                    }
                    names.extend(joint_name);
                }
                if !limits.is_empty() {
                    json.insert("limits".into(), limits.into());
                }
                if !names.is_empty() {
                    json.insert("joint_names".into(), names.into());
                }
                json.insert("screws".into(), screws.into());
            }
            _ => return Err(invalid("def", "must start with dh; or poe;")),
        }
        Self::from_json(&Value::Object(json).to_string())
    }
}

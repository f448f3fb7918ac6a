//! [`RobotDefinition`]'s JSON form (the module docs of [`super`] give the keys): every field read
//! and checked, an error naming the field and why, and the JSON written back.

use nalgebra::Matrix4;
use serde_json::{Map, Value};

use super::{
    DefinitionError, DhDefinition, DhJointDef, FieldProblem, PoeDefinition, RobotDefinition, ScrewFrame, TwistOrder,
    dh_convention_name, field, invalid, rigid,
};
use crate::kinematics::chain::JointKind;
use crate::robots::dh::DhConvention;

/// A number, or a string that [`crate::units::parse_number`] reads; finite.
pub(super) fn number(value: &Value, path: &str) -> Result<f64, DefinitionError> {
    let x = match value {
        Value::Number(n) => n.as_f64().ok_or_else(|| invalid(path, "not representable as a 64-bit float"))?,
        Value::String(s) => crate::units::parse_number("value", s)
            .map_err(|_| invalid(path, format!("cannot read '{s}' as a number (use decimals, pi/2, 30deg)")))?,
        _ => return Err(field(path, FieldProblem::WrongType { expected: "a number (or a string such as \"pi/2\")" })),
    };
    if x.is_finite() { Ok(x) } else { Err(invalid(path, "not a finite number")) }
}

fn get<'a>(object: &'a Map<String, Value>, key: &str, path: &str) -> Result<&'a Value, DefinitionError> {
    object.get(key).filter(|v| !v.is_null()).ok_or_else(|| field(&join(path, key), FieldProblem::Missing))
}

fn join(path: &str, key: &str) -> String {
    if path.is_empty() { key.to_owned() } else { format!("{path}.{key}") }
}

fn object<'a>(value: &'a Value, path: &str, allowed: &'static str) -> Result<&'a Map<String, Value>, DefinitionError> {
    let map = value.as_object().ok_or_else(|| field(path, FieldProblem::WrongType { expected: "an object" }))?;
    let names: Vec<&str> = allowed.split(", ").collect();
    if let Some(unknown) = map.keys().find(|k| !names.contains(&k.as_str())) {
        return Err(field(&join(path, unknown), FieldProblem::Unknown { allowed }));
    }
    Ok(map)
}

fn array<'a>(value: &'a Value, path: &str) -> Result<&'a [Value], DefinitionError> {
    value.as_array().map(Vec::as_slice).ok_or_else(|| field(path, FieldProblem::WrongType { expected: "an array" }))
}

fn string(value: &Value, path: &str) -> Result<String, DefinitionError> {
    let s = value.as_str().ok_or_else(|| field(path, FieldProblem::WrongType { expected: "a string" }))?;
    if s.trim().is_empty() { Err(invalid(path, "empty")) } else { Ok(s.to_owned()) }
}

fn limits(value: &Value, path: &str) -> Result<(f64, f64), DefinitionError> {
    let pair = array(value, path)?;
    let [lo, hi] = pair else {
        return Err(invalid(path, format!("expected [lower, upper], got {} numbers", pair.len())));
    };
    let (lo, hi) = (number(lo, &format!("{path}[0]"))?, number(hi, &format!("{path}[1]"))?);
    if lo < hi { Ok((lo, hi)) } else { Err(invalid(path, format!("lower {lo} must be below upper {hi}"))) }
}

/// A 4×4 rigid transform given as 4 rows of 4 numbers.
fn matrix4(value: &Value, path: &str) -> Result<Matrix4<f64>, DefinitionError> {
    let rows = array(value, path)?;
    if rows.len() != 4 {
        return Err(invalid(path, format!("expected 4 rows of 4 numbers, got {} rows", rows.len())));
    }
    let mut m = Matrix4::zeros();
    for (r, row) in rows.iter().enumerate() {
        let row_path = format!("{path}[{r}]");
        let entries = array(row, &row_path)?;
        if entries.len() != 4 {
            return Err(invalid(&row_path, format!("expected 4 numbers, got {}", entries.len())));
        }
        for (c, x) in entries.iter().enumerate() {
            m[(r, c)] = number(x, &format!("{row_path}[{c}]"))?;
        }
    }
    rigid(&m).map_err(|why| invalid(path, why))?;
    Ok(m)
}

/// An optional list with one entry per screw (`limits`, `joint_names`), each read by `read`.
fn per_screw<T>(
    map: &Map<String, Value>,
    key: &str,
    count: usize,
    read: impl Fn(&Value, &str) -> Result<T, DefinitionError>,
) -> Result<Option<Vec<T>>, DefinitionError> {
    let Some(value) = map.get(key).filter(|v| !v.is_null()) else { return Ok(None) };
    let entries = array(value, key)?;
    if entries.len() != count {
        return Err(invalid(key, format!("{} entries for {count} screws", entries.len())));
    }
    entries.iter().enumerate().map(|(i, e)| read(e, &format!("{key}[{i}]"))).collect::<Result<_, _>>().map(Some)
}

const DH_KEYS: &str = "name, convention, joints, base, tool";
const DH_JOINT_KEYS: &str = "name, type, a, alpha, d, theta, offset, limits";
const POE_KEYS: &str = "name, home, frame, order, screws, limits, joint_names";

impl RobotDefinition {
    /// Reads a robot definition from JSON text (module docs).
    pub fn from_json(text: &str) -> Result<Self, DefinitionError> {
        let value: Value = serde_json::from_str(text).map_err(|e| DefinitionError::Json { reason: e.to_string() })?;
        let map = value.as_object().ok_or_else(|| field("(top)", FieldProblem::WrongType { expected: "an object" }))?;
        if map.contains_key("screws") || map.contains_key("home") {
            Self::poe_from_json(&value).map(RobotDefinition::Poe)
        } else if map.contains_key("joints") || map.contains_key("convention") {
            Self::dh_from_json(&value).map(RobotDefinition::Dh)
        } else {
            Err(invalid(
                "(top)",
                "neither a DH robot (\"convention\", \"joints\") nor a screw list (\"home\", \"screws\")",
            ))
        }
    }

    fn dh_from_json(value: &Value) -> Result<DhDefinition, DefinitionError> {
        let map = object(value, "", DH_KEYS)?;
        let name = string(get(map, "name", "")?, "name")?;
        let convention = match get(map, "convention", "")?.as_str() {
            Some("standard") => DhConvention::Standard,
            Some("modified") => DhConvention::Modified,
            _ => return Err(invalid("convention", "must be \"standard\" or \"modified\"")),
        };
        let rows = array(get(map, "joints", "")?, "joints")?;
        if rows.is_empty() {
            return Err(invalid("joints", "a robot needs at least one joint"));
        }
        let mut joints = Vec::with_capacity(rows.len());
        for (i, row) in rows.iter().enumerate() {
            let path = format!("joints[{i}]");
            let j = object(row, &path, DH_JOINT_KEYS)?;
            let kind = match get(j, "type", &path)?.as_str() {
                Some("revolute") => JointKind::Revolute,
                Some("prismatic") => JointKind::Prismatic,
                _ => return Err(invalid(&join(&path, "type"), "must be \"revolute\" or \"prismatic\"")),
            };
            let present = |key: &str| j.get(key).is_some_and(|v| !v.is_null());
            let (fixed_key, variable_key) = match kind {
                JointKind::Revolute => ("d", "theta"),
                JointKind::Prismatic => ("theta", "d"),
            };
            // The joint variable's own field may be given as 0 (a table written out in full);
            // anything else is ambiguous with `offset`.
            let zero = j.get(variable_key).is_some_and(|v| v.as_f64() == Some(0.0));
            if present(variable_key) && !zero {
                return Err(invalid(
                    &join(&path, variable_key),
                    format!(
                        "{variable_key} is the joint variable of a {} joint ({variable_key} = q + offset): give a constant part as \"offset\"",
                        kind.name()
                    ),
                ));
            }
            let num = |key: &str| number(get(j, key, &path)?, &join(&path, key));
            joints.push(DhJointDef {
                name: j.get("name").filter(|v| !v.is_null()).map(|v| string(v, &join(&path, "name"))).transpose()?,
                kind,
                a: num("a")?,
                alpha: num("alpha")?,
                fixed: num(fixed_key)?,
                offset: if present("offset") { num("offset")? } else { 0.0 },
                limits: j
                    .get("limits")
                    .filter(|v| !v.is_null())
                    .map(|v| limits(v, &join(&path, "limits")))
                    .transpose()?,
            });
        }
        let transform = |key: &str| map.get(key).filter(|v| !v.is_null()).map(|v| matrix4(v, key)).transpose();
        Ok(DhDefinition { name, convention, joints, base: transform("base")?, tool: transform("tool")? })
    }

    fn poe_from_json(value: &Value) -> Result<PoeDefinition, DefinitionError> {
        let map = object(value, "", POE_KEYS)?;
        let name = string(get(map, "name", "")?, "name")?;
        let home = matrix4(get(map, "home", "")?, "home")?;
        let frame = match get(map, "frame", "")?.as_str() {
            Some("space") => ScrewFrame::Space,
            Some("body") => ScrewFrame::Body,
            _ => return Err(invalid("frame", "must be \"space\" or \"body\"")),
        };
        let order = match get(map, "order", "")?.as_str() {
            Some("vw") => TwistOrder::Vw,
            Some("wv") => TwistOrder::Wv,
            _ => return Err(invalid("order", "must be \"vw\" ([v; ω]) or \"wv\" ([ω; v], Lynch–Park)")),
        };
        let list = array(get(map, "screws", "")?, "screws")?;
        if list.is_empty() {
            return Err(invalid("screws", "a robot needs at least one screw"));
        }
        let mut screws = Vec::with_capacity(list.len());
        for (i, s) in list.iter().enumerate() {
            let path = format!("screws[{i}]");
            let numbers = array(s, &path)?;
            if numbers.len() != 6 {
                return Err(invalid(&path, format!("expected 6 numbers, got {}", numbers.len())));
            }
            let mut screw = [0.0; 6];
            for (k, x) in numbers.iter().enumerate() {
                screw[k] = number(x, &format!("{path}[{k}]"))?;
            }
            screws.push(screw);
        }
        let limits = per_screw(map, "limits", screws.len(), limits)?;
        let joint_names = per_screw(map, "joint_names", screws.len(), string)?;
        let definition = PoeDefinition { name, home, frame, order, screws, limits, joint_names };
        definition.space_screws()?;
        Ok(definition)
    }

    /// The definition as the JSON file format (module docs), numbers in shortest round-trip form.
    pub fn to_json(&self) -> String {
        let rows = |m: &Matrix4<f64>| {
            Value::from((0..4).map(|r| (0..4).map(|c| m[(r, c)]).collect::<Vec<f64>>()).collect::<Vec<_>>())
        };
        let mut map = Map::new();
        match self {
            RobotDefinition::Dh(d) => {
                map.insert("name".into(), d.name.clone().into());
                map.insert("convention".into(), dh_convention_name(d.convention).into());
                let joints: Vec<Value> = d
                    .joints
                    .iter()
                    .map(|j| {
                        let mut row = Map::new();
                        if let Some(name) = &j.name {
                            row.insert("name".into(), name.clone().into());
                        }
                        row.insert("type".into(), j.kind.name().into());
                        row.insert("a".into(), j.a.into());
                        row.insert("alpha".into(), j.alpha.into());
                        let fixed = if j.kind == JointKind::Revolute { "d" } else { "theta" };
                        row.insert(fixed.into(), j.fixed.into());
                        row.insert("offset".into(), j.offset.into());
                        if let Some((lo, hi)) = j.limits {
                            row.insert("limits".into(), vec![lo, hi].into());
                        }
                        Value::Object(row)
                    })
                    .collect();
                map.insert("joints".into(), joints.into());
                if let Some(base) = &d.base {
                    map.insert("base".into(), rows(base));
                }
                if let Some(tool) = &d.tool {
                    map.insert("tool".into(), rows(tool));
                }
            }
            RobotDefinition::Poe(p) => {
                map.insert("name".into(), p.name.clone().into());
                map.insert("home".into(), rows(&p.home));
                map.insert("frame".into(), if p.frame == ScrewFrame::Space { "space" } else { "body" }.into());
                map.insert("order".into(), if p.order == TwistOrder::Vw { "vw" } else { "wv" }.into());
                map.insert("screws".into(), p.screws.iter().map(|s| s.to_vec()).collect::<Vec<_>>().into());
                if let Some(limits) = &p.limits {
                    map.insert("limits".into(), limits.iter().map(|&(lo, hi)| vec![lo, hi]).collect::<Vec<_>>().into());
                }
                if let Some(names) = &p.joint_names {
                    map.insert("joint_names".into(), names.clone().into());
                }
            }
        }
        let mut text = serde_json::to_string_pretty(&Value::Object(map)).unwrap_or_default();
        text.push('\n');
        text
    }
}

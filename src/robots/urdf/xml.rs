//! URDF text → [`UrdfModel`]: the elements and attributes that describe a robot, read the way
//! ROS's own parser (urdfdom, which RViz and Pinocchio use) reads them, so a file that ROS
//! opens opens here too.
//!
//! Where urdfdom is lenient we are too, and where a file has an oddity that urdfdom refuses but
//! that does not change the chain (a `<texture/>` without `filename`, a robot without a name, a
//! revolute joint without `<limit>`, a visual without geometry, a namespace prefix nobody
//! declared), the file still loads and the oddity is written to [`UrdfModel::notes`]: a visual
//! is skipped, never the robot. What makes a chain unreadable (a joint without parent, child or
//! type, a number that is not one, XML that is not well formed) is a [`UrdfParseError`] with
//! the line it is on. Unexpanded xacro is refused with the command to expand it.
//!
//! Only un-prefixed elements count (as in urdfdom, `<gazebo:link>` is not a link); numbers are
//! decimals separated by whitespace (`f64` syntax, so `nan`/`inf` read and are refused later by
//! the chain's checks). This module reads structure only; `super::tree` and `super::chain`
//! give it meaning.

use std::collections::HashMap;

// Re-exported: these types were declared here before model.rs held them.
pub use super::model::{
    JointType, Limit, MaterialRef, Mimic, Pose, UrdfGeometry, UrdfJoint, UrdfLink, UrdfModel, UrdfVisual,
};

/// The XML namespaces of xacro (both spellings are in use).
const XACRO_NAMESPACES: [&str; 3] =
    ["http://www.ros.org/wiki/xacro", "http://wiki.ros.org/xacro", "urn:jaclab:undeclared:xacro"];

/// At most this many XML nodes are read (bounds memory on hostile input; a 64 MiB URDF of
/// typical density has about 2 million).
pub const MAX_XML_NODES: u32 = 8_000_000;

/// Elements may nest at most this deep (a URDF needs 5; the XML parser recurses per level, so
/// a hostile file must not reach the stack's end, least of all in the browser).
pub const MAX_XML_DEPTH: usize = 256;

/// How many undeclared namespace prefixes are tolerated before the file is refused.
const MAX_UNDECLARED_PREFIXES: usize = 16;

/// Why URDF text could not be read as a robot.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum UrdfParseError {
    /// Not well-formed XML.
    #[error("not well-formed XML: {message}")]
    Xml {
        /// The XML parser's message, with its line and column.
        message: String,
    },
    /// The top element is not `<robot>`.
    #[error("not a URDF: the top element is <{found}>, not <robot>")]
    NotUrdf {
        /// The element found.
        found: String,
    },
    /// The file uses xacro, which must be expanded first.
    #[error(
        "line {line}: this is xacro, not plain URDF ({what}); expand it first with `xacro FILE.urdf.xacro > FILE.urdf` (ROS: `ros2 run xacro xacro …`)"
    )]
    Xacro {
        /// Line of the first xacro construct.
        line: u32,
        /// What gave it away.
        what: String,
    },
    /// `<robot>` holds no `<link>`.
    #[error("the URDF has no links: <robot> must hold at least one <link>")]
    NoLinks,
    /// A required attribute is missing.
    #[error("line {line}: <{element}> has no '{attribute}' attribute")]
    MissingAttribute {
        /// The element.
        element: &'static str,
        /// The attribute.
        attribute: &'static str,
        /// Its line.
        line: u32,
    },
    /// A required child element is missing.
    #[error("line {line}: joint '{joint}' has no <{element} link=\"…\"/>")]
    MissingElement {
        /// The joint.
        joint: String,
        /// `parent` or `child`.
        element: &'static str,
        /// The joint's line.
        line: u32,
    },
    /// A number that is not one.
    #[error("line {line}: <{element} {attribute}=\"{value}\">: '{token}' is not a number")]
    BadNumber {
        /// The element.
        element: &'static str,
        /// The attribute.
        attribute: &'static str,
        /// The whole attribute value.
        value: String,
        /// The token that failed.
        token: String,
        /// Its line.
        line: u32,
    },
    /// A list of numbers with the wrong length.
    #[error("line {line}: <{element} {attribute}=\"{value}\">: expected {expected} numbers, found {found}")]
    WrongCount {
        /// The element.
        element: &'static str,
        /// The attribute.
        attribute: &'static str,
        /// The whole attribute value.
        value: String,
        /// How many were expected.
        expected: usize,
        /// How many there are.
        found: usize,
        /// Its line.
        line: u32,
    },
    /// A joint type URDF does not have.
    #[error(
        "line {line}: joint '{joint}' has type '{kind}' (URDF joint types: revolute, continuous, prismatic, fixed, floating, planar)"
    )]
    UnknownJointType {
        /// The joint.
        joint: String,
        /// The type written.
        kind: String,
        /// Its line.
        line: u32,
    },
}

/// A node's line number.
fn line_of(doc: &roxmltree::Document<'_>, node: roxmltree::Node<'_, '_>) -> u32 {
    doc.text_pos_at(node.range().start).row
}

/// Reads `text` as URDF; a robot without a name is called `fallback_name`.
pub fn parse(text: &str, fallback_name: &str) -> Result<UrdfModel, UrdfParseError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    if let Some(message) = refuse_before_parsing(text) {
        return Err(UrdfParseError::Xml { message });
    }
    let options = roxmltree::ParsingOptions { allow_dtd: true, nodes_limit: MAX_XML_NODES };
    let mut notes = Vec::new();
    // Namespace prefixes that are used but never declared (seen in published files) are an
    // error to an XML parser but not to ROS's: declare them and read on.
    let owned: String;
    let doc = match roxmltree::Document::parse_with_options(text, options) {
        Ok(doc) => doc,
        Err(roxmltree::Error::UnknownNamespace(..)) => {
            owned = declare_prefixes(text, options, &mut notes)?;
            roxmltree::Document::parse_with_options(&owned, options)
                .map_err(|e| UrdfParseError::Xml { message: e.to_string() })?
        }
        Err(e) => return Err(UrdfParseError::Xml { message: e.to_string() }),
    };
    read_robot(&doc, fallback_name, notes)
}

/// Why `text` must not reach the XML parser, if it must not: elements nesting deeper than
/// [`MAX_XML_DEPTH`] (with the line), or an entity whose value holds markup (its expansion
/// could nest without limit; ROS's parser expands no entities at all). A scan of the markup only
/// (tags, comments, CDATA, processing instructions, the DTD, quoted attribute values). The
/// COLLADA reader uses it too.
pub fn refuse_before_parsing(text: &str) -> Option<String> {
    let b = text.as_bytes();
    let skip_to = |from: usize, end: &[u8]| -> usize {
        b[from..].windows(end.len()).position(|w| w == end).map_or(b.len(), |p| from + p + end.len())
    };
    let (mut i, mut depth) = (0usize, 0usize);
    while i < b.len() {
        if b[i] != b'<' {
            i += 1;
            continue;
        }
        let rest = &b[i..];
        if rest.starts_with(b"<!--") {
            i = skip_to(i, b"-->");
        } else if rest.starts_with(b"<![CDATA[") {
            i = skip_to(i, b"]]>");
        } else if rest.starts_with(b"<?") {
            i = skip_to(i, b"?>");
        } else if rest.starts_with(b"<!") {
            match skip_declaration(b, i) {
                Ok(end) => i = end,
                Err(why) => return Some(why),
            }
        } else if rest.starts_with(b"</") {
            depth = depth.saturating_sub(1);
            i = skip_to(i, b">");
        } else {
            // A start tag: find its end outside quotes.
            let mut j = i + 1;
            let mut quote = None;
            while j < b.len() {
                match (quote, b[j]) {
                    (None, b'"' | b'\'') => quote = Some(b[j]),
                    (Some(q), c) if c == q => quote = None,
                    (None, b'>') => break,
                    _ => {}
                }
                j += 1;
            }
            if j < b.len() && b[j - 1] != b'/' {
                depth += 1;
                if depth > MAX_XML_DEPTH {
                    let line = text[..i].matches('\n').count() + 1;
                    return Some(format!("elements nest more than {MAX_XML_DEPTH} deep (line {line})"));
                }
            }
            i = j + 1;
        }
    }
    None
}

/// Skips a `<!…>` declaration starting at `i` (a `<!DOCTYPE …>` with its internal subset
/// `[…]`, quotes and comments respected); refuses an `<!ENTITY>` whose value holds markup.
fn skip_declaration(b: &[u8], i: usize) -> Result<usize, String> {
    let mut j = i + 2;
    let mut quote: Option<(u8, usize)> = None;
    let mut subset = false;
    while j < b.len() {
        let c = b[j];
        match quote {
            Some((q, start)) => {
                if c == q {
                    quote = None;
                    let declaration_start = b[..start].windows(2).rposition(|w| w == b"<!").unwrap_or(0);
                    let is_entity = b[declaration_start..].starts_with(b"<!ENTITY");
                    if subset && is_entity && b[start..j].contains(&b'<') {
                        return Err("a DTD entity holds markup, which is not supported in URDF".to_owned());
                    }
                }
            }
            None if subset && b[j..].starts_with(b"<!--") => {
                j = b[j..].windows(3).position(|w| w == b"-->").map_or(b.len(), |p| j + p + 3);
                continue;
            }
            None => match c {
                b'"' | b'\'' => quote = Some((c, j + 1)),
                b'[' if !subset => subset = true,
                b']' if subset => subset = false,
                b'>' if !subset => return Ok(j + 1),
                _ => {}
            },
        }
        j += 1;
    }
    Ok(b.len())
}

/// `text` with a declaration on the top element for each namespace prefix that is used but
/// never declared (seen in published files: an error to an XML parser, not to ROS's).
fn declare_prefixes(
    text: &str,
    options: roxmltree::ParsingOptions,
    notes: &mut Vec<String>,
) -> Result<String, UrdfParseError> {
    let mut patched = text.to_owned();
    let mut declared: Vec<String> = Vec::new();
    loop {
        match roxmltree::Document::parse_with_options(&patched, options) {
            Ok(_) => return Ok(patched),
            Err(roxmltree::Error::UnknownNamespace(prefix, _))
                if declared.len() < MAX_UNDECLARED_PREFIXES && !declared.contains(&prefix) =>
            {
                let at = root_tag_end(&patched)
                    .ok_or_else(|| UrdfParseError::Xml { message: format!("unknown namespace prefix '{prefix}'") })?;
                patched.insert_str(at, &format!(" xmlns:{prefix}=\"urn:jaclab:undeclared:{prefix}\""));
                notes.push(format!("namespace prefix '{prefix}' is used but not declared; its elements are ignored"));
                declared.push(prefix);
            }
            Err(e) => return Err(UrdfParseError::Xml { message: e.to_string() }),
        }
    }
}

/// Where the attributes of the top element end (`<robot …` → the index of its `>` or `/>`).
fn root_tag_end(text: &str) -> Option<usize> {
    let mut at = 0;
    loop {
        let start = at + text[at..].find('<')?;
        let rest = &text[start..];
        if rest.starts_with("<?") {
            at = start + rest.find("?>")? + 2;
        } else if rest.starts_with("<!--") {
            at = start + rest.find("-->")? + 3;
        } else if rest.starts_with("<!") {
            at = start + rest.find('>')? + 1;
        } else {
            // The element name ends at the first whitespace, `/` or `>`.
            let name_end = rest.find(|c: char| c.is_whitespace() || c == '/' || c == '>')?;
            return Some(start + name_end);
        }
    }
}

/// Whether `node` is an element named `name` that urdfdom would see (no foreign prefix).
fn is(node: &roxmltree::Node<'_, '_>, name: &str, default_ns: Option<&str>) -> bool {
    node.is_element() && node.tag_name().name() == name && node.tag_name().namespace() == default_ns
}

struct Reader<'d, 'i> {
    doc: &'d roxmltree::Document<'i>,
    default_ns: Option<&'d str>,
    notes: Vec<String>,
}

fn read_robot(
    doc: &roxmltree::Document<'_>,
    fallback_name: &str,
    notes: Vec<String>,
) -> Result<UrdfModel, UrdfParseError> {
    let root = doc.root_element();
    check_xacro(doc)?;
    let default_ns = root.tag_name().namespace();
    if root.tag_name().name() != "robot" {
        return Err(UrdfParseError::NotUrdf { found: root.tag_name().name().to_owned() });
    }
    let mut reader = Reader { doc, default_ns, notes };
    let name = match root.attribute("name") {
        Some(name) if !name.trim().is_empty() => name.to_owned(),
        _ => {
            reader.notes.push(format!("line {}: <robot> has no name; called '{fallback_name}'", line_of(doc, root)));
            fallback_name.to_owned()
        }
    };
    let mut materials = HashMap::new();
    let mut links = Vec::new();
    let mut joints = Vec::new();
    for child in root.children() {
        if is(&child, "material", default_ns) {
            let line = line_of(doc, child);
            let Some(name) = child.attribute("name") else {
                reader.notes.push(format!("line {line}: a top-level <material> without a name is ignored"));
                continue;
            };
            match reader.material_color(child, name) {
                Some(color) => {
                    materials.insert(name.to_owned(), color);
                }
                None if has_texture_file(child, default_ns) => {}
                None => reader.notes.push(format!("line {line}: material '{name}' has no colour")),
            }
        } else if is(&child, "link", default_ns) {
            links.push(reader.link(child)?);
        } else if is(&child, "joint", default_ns) {
            joints.push(reader.joint(child)?);
        }
    }
    if links.is_empty() {
        return Err(UrdfParseError::NoLinks);
    }
    Ok(UrdfModel { name, links, joints, materials, notes: reader.notes })
}

/// Refuses unexpanded xacro: an element or attribute in the xacro namespace (or prefixed
/// `xacro:`), or a `${…}` / `$(…)` substitution in an attribute.
fn check_xacro(doc: &roxmltree::Document<'_>) -> Result<(), UrdfParseError> {
    for node in doc.descendants().filter(roxmltree::Node::is_element) {
        let line = || line_of(doc, node);
        let namespace = node.tag_name().namespace().unwrap_or_default();
        if XACRO_NAMESPACES.contains(&namespace) {
            return Err(UrdfParseError::Xacro { line: line(), what: format!("<xacro:{}>", node.tag_name().name()) });
        }
        for attribute in node.attributes() {
            let value = attribute.value();
            if value.contains("${") || value.contains("$(") {
                return Err(UrdfParseError::Xacro {
                    line: line(),
                    what: format!("{}=\"{}\"", attribute.name(), clip(value)),
                });
            }
        }
    }
    Ok(())
}

fn clip(text: &str) -> String {
    let mut clipped: String = text.chars().take(40).collect();
    if clipped.len() < text.len() {
        clipped.push('…');
    }
    clipped
}

fn has_texture_file(node: roxmltree::Node<'_, '_>, default_ns: Option<&str>) -> bool {
    node.children().any(|c| is(&c, "texture", default_ns) && c.attribute("filename").is_some())
}

impl Reader<'_, '_> {
    fn line(&self, node: roxmltree::Node<'_, '_>) -> u32 {
        line_of(self.doc, node)
    }

    fn child<'a, 'i>(&self, node: roxmltree::Node<'a, 'i>, name: &str) -> Option<roxmltree::Node<'a, 'i>> {
        node.children().find(|c| is(c, name, self.default_ns))
    }

    /// `N` numbers from an attribute.
    fn numbers<const N: usize>(
        &self,
        node: roxmltree::Node<'_, '_>,
        element: &'static str,
        attribute: &'static str,
        value: &str,
    ) -> Result<[f64; N], UrdfParseError> {
        let line = self.line(node);
        let mut out = [0.0; N];
        let tokens: Vec<&str> = value.split_whitespace().collect();
        if tokens.len() != N {
            return Err(UrdfParseError::WrongCount {
                element,
                attribute,
                value: clip(value),
                expected: N,
                found: tokens.len(),
                line,
            });
        }
        for (slot, token) in out.iter_mut().zip(&tokens) {
            *slot = token.parse().map_err(|_| UrdfParseError::BadNumber {
                element,
                attribute,
                value: clip(value),
                token: clip(token),
                line,
            })?;
        }
        Ok(out)
    }

    /// An optional attribute of `N` numbers.
    fn optional<const N: usize>(
        &self,
        node: roxmltree::Node<'_, '_>,
        element: &'static str,
        attribute: &'static str,
    ) -> Result<Option<[f64; N]>, UrdfParseError> {
        node.attribute(attribute).map(|v| self.numbers::<N>(node, element, attribute, v)).transpose()
    }

    fn required<const N: usize>(
        &self,
        node: roxmltree::Node<'_, '_>,
        element: &'static str,
        attribute: &'static str,
    ) -> Result<[f64; N], UrdfParseError> {
        self.optional::<N>(node, element, attribute)?.ok_or(UrdfParseError::MissingAttribute {
            element,
            attribute,
            line: self.line(node),
        })
    }

    fn pose(&self, parent: roxmltree::Node<'_, '_>) -> Result<Pose, UrdfParseError> {
        let Some(origin) = self.child(parent, "origin") else { return Ok(Pose::default()) };
        Ok(Pose {
            xyz: self.optional::<3>(origin, "origin", "xyz")?.unwrap_or_default(),
            rpy: self.optional::<3>(origin, "origin", "rpy")?.unwrap_or_default(),
        })
    }

    fn name(&self, node: roxmltree::Node<'_, '_>, element: &'static str) -> Result<String, UrdfParseError> {
        node.attribute("name").map(str::to_owned).ok_or(UrdfParseError::MissingAttribute {
            element,
            attribute: "name",
            line: self.line(node),
        })
    }

    fn material_color(&mut self, material: roxmltree::Node<'_, '_>, name: &str) -> Option<[f64; 4]> {
        if let Some(texture) = self.child(material, "texture")
            && texture.attribute("filename").is_none()
        {
            let line = self.line(texture);
            self.notes.push(format!("line {line}: material '{name}' has a <texture/> without filename (ignored)"));
        }
        let color = self.child(material, "color")?;
        let rgba = color.attribute("rgba")?;
        match self.numbers::<4>(color, "color", "rgba", rgba) {
            Ok(c) => Some(c),
            Err(e) => {
                self.notes.push(format!("material '{name}': {e} (no colour)"));
                None
            }
        }
    }

    fn link(&mut self, node: roxmltree::Node<'_, '_>) -> Result<UrdfLink, UrdfParseError> {
        let name = self.name(node, "link")?;
        let mut visuals = Vec::new();
        let default_ns = self.default_ns;
        for visual in node.children().filter(|c| is(c, "visual", default_ns)) {
            match self.visual(visual) {
                Ok(v) => visuals.push(v),
                Err(reason) => {
                    let line = self.line(visual);
                    self.notes.push(format!("line {line}: a <visual> of link '{name}' is not drawn: {reason}"));
                }
            }
        }
        Ok(UrdfLink { name, visuals })
    }

    /// A visual, or why it cannot be drawn (never an error of the file: visuals do not change
    /// the kinematics).
    fn visual(&mut self, node: roxmltree::Node<'_, '_>) -> Result<UrdfVisual, String> {
        let origin = self.pose(node).map_err(|e| e.to_string())?;
        let geometry = self.child(node, "geometry").ok_or("it has no <geometry>")?;
        let shape = geometry.children().find(roxmltree::Node::is_element).ok_or("its <geometry> is empty")?;
        let text = |e: UrdfParseError| e.to_string();
        let geometry = match shape.tag_name().name() {
            "box" => UrdfGeometry::Box { size: self.required::<3>(shape, "box", "size").map_err(text)? },
            "cylinder" => UrdfGeometry::Cylinder {
                radius: self.required::<1>(shape, "cylinder", "radius").map_err(text)?[0],
                length: self.required::<1>(shape, "cylinder", "length").map_err(text)?[0],
            },
            "capsule" => UrdfGeometry::Capsule {
                radius: self.required::<1>(shape, "capsule", "radius").map_err(text)?[0],
                length: self.required::<1>(shape, "capsule", "length").map_err(text)?[0],
            },
            "sphere" => {
                UrdfGeometry::Sphere { radius: self.required::<1>(shape, "sphere", "radius").map_err(text)?[0] }
            }
            "mesh" => UrdfGeometry::Mesh {
                filename: shape.attribute("filename").ok_or("its <mesh> has no filename")?.trim().to_owned(),
                scale: self.optional::<3>(shape, "mesh", "scale").map_err(text)?.unwrap_or([1.0; 3]),
            },
            other => return Err(format!("unknown geometry <{other}>")),
        };
        let material = match self.child(node, "material") {
            Some(m) => {
                let name = m.attribute("name").unwrap_or_default().to_owned();
                let color = self.material_color(m, &name);
                Some(MaterialRef { name, color })
            }
            None => None,
        };
        Ok(UrdfVisual { origin, geometry, material })
    }

    fn joint(&mut self, node: roxmltree::Node<'_, '_>) -> Result<UrdfJoint, UrdfParseError> {
        let line = self.line(node);
        let name = self.name(node, "joint")?;
        let kind = node.attribute("type").ok_or(UrdfParseError::MissingAttribute {
            element: "joint",
            attribute: "type",
            line,
        })?;
        let joint_type = match kind {
            "revolute" => JointType::Revolute,
            "continuous" => JointType::Continuous,
            "prismatic" => JointType::Prismatic,
            "fixed" => JointType::Fixed,
            "floating" => JointType::Floating,
            "planar" => JointType::Planar,
            "spherical" => JointType::Spherical,
            other => return Err(UrdfParseError::UnknownJointType { joint: name, kind: clip(other), line }),
        };
        let link_of = |element: &'static str| -> Result<String, UrdfParseError> {
            self.child(node, element)
                .and_then(|e| e.attribute("link"))
                .map(str::to_owned)
                .ok_or_else(|| UrdfParseError::MissingElement { joint: name.clone(), element, line })
        };
        let parent = link_of("parent")?;
        let child = link_of("child")?;
        let origin = self.pose(node)?;
        let axis = match self.child(node, "axis") {
            None => [1.0, 0.0, 0.0],
            Some(axis) => match self.optional::<3>(axis, "axis", "xyz")? {
                Some(xyz) => xyz,
                None => {
                    if joint_type.is_movable() {
                        let line = self.line(axis);
                        self.notes.push(format!(
                            "line {line}: joint '{name}' has an <axis> without xyz; the URDF default 1 0 0 is used"
                        ));
                    }
                    [1.0, 0.0, 0.0]
                }
            },
        };
        let limit = match self.child(node, "limit") {
            Some(limit) => Some(Limit {
                lower: self.optional::<1>(limit, "limit", "lower")?.map_or(0.0, |v| v[0]),
                upper: self.optional::<1>(limit, "limit", "upper")?.map_or(0.0, |v| v[0]),
            }),
            None => {
                if matches!(joint_type, JointType::Revolute | JointType::Prismatic) {
                    self.notes.push(format!(
                        "line {line}: {} joint '{name}' has no <limit>; it is taken as unlimited",
                        joint_type.name()
                    ));
                }
                None
            }
        };
        let mimic = match self.child(node, "mimic") {
            Some(m) => Some(Mimic {
                joint: m
                    .attribute("joint")
                    .ok_or(UrdfParseError::MissingAttribute {
                        element: "mimic",
                        attribute: "joint",
                        line: self.line(m),
                    })?
                    .to_owned(),
                multiplier: self.optional::<1>(m, "mimic", "multiplier")?.map_or(1.0, |v| v[0]),
                offset: self.optional::<1>(m, "mimic", "offset")?.map_or(0.0, |v| v[0]),
            }),
            None => None,
        };
        Ok(UrdfJoint { name, joint_type, parent, child, origin, axis, limit, mimic, line })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(text: &str) -> Result<UrdfModel, UrdfParseError> {
        parse(text, "fallback")
    }

    #[test]
    fn defaults_and_values() {
        let m = read(
            r#"<?xml version="1.0"?>
            <robot name="r">
              <material name="red"><color rgba="1 0 0 1"/></material>
              <link name="a"><visual><geometry><box size="1 2 3"/></geometry><material name="red"/></visual></link>
              <link name="b"/>
              <joint name="j" type="continuous"><parent link="a"/><child link="b"/>
                <origin xyz=" 0.1  0.2
                  0.3 " rpy="1e-1 +0 -.5"/></joint>
            </robot>"#,
        )
        .unwrap();
        assert_eq!(m.name, "r");
        assert_eq!(m.materials["red"], [1.0, 0.0, 0.0, 1.0]);
        assert_eq!(m.links.len(), 2);
        assert_eq!(m.links[0].visuals[0].geometry, UrdfGeometry::Box { size: [1.0, 2.0, 3.0] });
        let j = &m.joints[0];
        assert_eq!((j.joint_type, j.parent.as_str(), j.child.as_str()), (JointType::Continuous, "a", "b"));
        assert_eq!(j.origin, Pose { xyz: [0.1, 0.2, 0.3], rpy: [0.1, 0.0, -0.5] });
        assert_eq!(j.axis, [1.0, 0.0, 0.0], "the URDF default axis");
        assert_eq!(j.line, 6);
        assert!(m.notes.is_empty(), "{:?}", m.notes);
    }

    #[test]
    fn what_urdfdom_tolerates_loads_with_a_note() {
        let m = read(
            r#"<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
              <material name="skin"><texture/><color rgba="0.5 0.5 0.5 1"/></material>
              <link name="a">
                <visual><geometry><mesh filename="package://p/m.stl"/></geometry>
                  <material name="x"><texture/></material></visual>
                <visual><origin xyz="0 0 0"/></visual>
                <visual><geometry><cone radius="1"/></geometry></visual>
                <gazebo:sensor name="cam"/>
              </link>
              <link name="b"/>
              <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis/></joint>
            </robot>"#,
        )
        .unwrap();
        assert_eq!(m.name, "fallback");
        assert_eq!(m.links[0].visuals.len(), 1, "the unreadable visuals are skipped");
        assert_eq!(m.joints[0].limit, None);
        let notes = m.notes.join("\n");
        for expected in
            ["'gazebo'", "no name", "<texture/> without filename", "no <geometry>", "<cone>", "<axis>", "no <limit>"]
        {
            assert!(notes.contains(expected), "{expected} not in:\n{notes}");
        }
    }

    #[test]
    fn errors_name_the_line() {
        type Expect = fn(&UrdfParseError) -> bool;
        let cases: [(&str, Expect); 9] = [
            ("<robot name='r'/>", |e| *e == UrdfParseError::NoLinks),
            ("<sdf/>", |e| matches!(e, UrdfParseError::NotUrdf { .. })),
            ("<robot><link name='a'>", |e| matches!(e, UrdfParseError::Xml { .. })),
            ("<robot>\n<link/></robot>", |e| matches!(e, UrdfParseError::MissingAttribute { line: 2, .. })),
            ("<robot><link name='a'/>\n\n<joint name='j' type='fixed'><child link='a'/></joint></robot>", |e| {
                matches!(e, UrdfParseError::MissingElement { element: "parent", line: 3, .. })
            }),
            (
                "<robot><link name='a'/><joint name='j' type='ball'><parent link='a'/><child link='a'/></joint></robot>",
                |e| matches!(e, UrdfParseError::UnknownJointType { .. }),
            ),
            (
                "<robot><link name='a'/><joint name='j' type='fixed'><parent link='a'/><child link='a'/><origin xyz='0 x 0'/></joint></robot>",
                |e| matches!(e, UrdfParseError::BadNumber { .. }),
            ),
            (
                "<robot><link name='a'/><joint name='j' type='fixed'><parent link='a'/><child link='a'/><origin rpy='0 0'/></joint></robot>",
                |e| matches!(e, UrdfParseError::WrongCount { expected: 3, found: 2, .. }),
            ),
            (
                "<robot xmlns:xacro='http://www.ros.org/wiki/xacro'>\n<xacro:property name='l' value='1'/><link name='a'/></robot>",
                |e| matches!(e, UrdfParseError::Xacro { line: 2, .. }),
            ),
        ];
        for (text, expected) in cases {
            let err = read(text).unwrap_err();
            assert!(expected(&err), "{text}: {err:?}");
        }
        let err = read("<robot name='r'><link name='a'><visual><geometry><box size='${l} 1 1'/></geometry></visual></link></robot>")
            .unwrap_err();
        assert!(err.to_string().contains("xacro FILE.urdf.xacro > FILE.urdf"), "{err}");
    }

    #[test]
    fn hostile_xml_is_bounded() {
        // Entity expansion ("billion laughs") is refused by the XML parser, not expanded.
        let mut text = String::from("<?xml version='1.0'?><!DOCTYPE r [<!ENTITY a0 'xxxxxxxxxx'>");
        for i in 1..10 {
            let prev = format!("&a{};", i - 1);
            text.push_str(&format!("<!ENTITY a{i} '{}'>", prev.repeat(10)));
        }
        text.push_str("]><robot name='&a9;'><link name='a'/></robot>");
        assert!(matches!(read(&text), Err(UrdfParseError::Xml { .. })));
        // Deep nesting is an error, not a stack overflow, however the DTD before it looks.
        let deep = format!("{}{}</robot>", "<a>".repeat(100_000), "</a>".repeat(100_000));
        for head in ["<robot>", "<!DOCTYPE robot [ ] ><robot>", "<!DOCTYPE robot SYSTEM \"a[1].dtd\"><robot>"] {
            let err = read(&format!("{head}{deep}")).unwrap_err();
            assert!(err.to_string().contains("nest more than 256 deep"), "{head}: {err}");
        }
        // An entity that expands to markup is refused before it can nest.
        let nested = format!(
            "<!DOCTYPE r [<!ENTITY e \"{}{}\">]><robot>&e;<link name='x'/></robot>",
            "<a>".repeat(10),
            "</a>".repeat(10)
        );
        let err = read(&nested).unwrap_err();
        assert!(err.to_string().contains("entity holds markup"), "{err}");
        // A harmless DTD with a comment and quotes still reads.
        let fine =
            "<!DOCTYPE robot [ <!-- it's fine --> <!ENTITY len '0.5'> ]><robot name='r'><link name='a'/></robot>";
        assert_eq!(read(fine).unwrap().links.len(), 1);
    }
}

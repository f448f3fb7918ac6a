//! COLLADA (`.dae`) meshes, read with `roxmltree`: every triangle of every geometry the visual
//! scene instances, placed by its node transforms and the file's `<unit meter>`.
//!
//! What is read: `<triangles>`, `<polylist>`, `<polygons>` (outer loops; holes are not cut),
//! `<trifans>` and `<tristrips>` (lines have no surface and are skipped); `VERTEX` positions
//! with normals from `NORMAL` inputs (of the primitive or of `<vertices>`), or flat normals
//! where a file has none; node transforms `matrix`, `translate`, `rotate`, `scale`, `lookat`
//! (`skew` is not applied, as in assimp and so in rviz), nested nodes and `instance_node`. A
//! geometry instanced twice is drawn twice; a mirroring transform keeps the triangles facing
//! out. `up_axis` is not applied (rviz does not either: ROS meshes are read as written). A file
//! whose scene instances no geometry draws all of its geometries. Controllers (skinning),
//! materials and textures are not read.
//!
//! Every reference, count, offset and index is checked against the file: a malformed file is a
//! [`ColladaError`], never a panic. (This replaced mesh-loader's COLLADA reader, which panics on
//! such files; see `fuzz/README.md`.)

use std::collections::HashMap;
use std::sync::Arc;

use nalgebra::{Matrix3, Matrix4, Vector3};
use roxmltree::{Document, Node};

use crate::robots::urdf::xml::{MAX_XML_NODES, refuse_before_parsing};

/// Triangles with one position and one normal per corner (three corners per triangle,
/// counter-clockwise seen from outside).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Triangles {
    /// Corner positions in metres, in the file's scene frame.
    pub positions: Vec<[f32; 3]>,
    /// Unit normals, one per corner.
    pub normals: Vec<[f32; 3]>,
}

/// Why a COLLADA file could not be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ColladaError {
    /// Neither UTF-8 nor UTF-16 with a byte-order mark.
    #[error("not UTF-8 or UTF-16 text")]
    Encoding,
    /// Not well-formed XML (or it has a DTD).
    #[error("not XML: {0}")]
    Xml(String),
    /// Well-formed XML of another kind.
    #[error("not a COLLADA document (the root element is <{0}>)")]
    NotCollada(String),
    /// An element whose content contradicts the format or the rest of the file.
    #[error("<{element}>: {problem}")]
    Malformed {
        /// The element's tag (and id where it has one).
        element: String,
        /// What is wrong.
        problem: String,
    },
    /// A `#id` reference to nothing in the file (references to other files are not followed).
    #[error("'{0}' refers to nothing in this file")]
    Unresolved(String),
    /// More triangles than the caller allows.
    #[error("more than {limit} triangles")]
    TooManyTriangles {
        /// The limit.
        limit: usize,
    },
}

/// Node nesting (through `<node>` and `instance_node`) deeper than this is refused: it also
/// ends `instance_node` cycles.
pub const MAX_NODE_DEPTH: usize = 256;

/// Numbers (coordinates and indices) that the app reads per [`ColladaReader::step`], a frame's
/// share: about 1.5 MB of a file's text, 4–7 ms natively and about four times that in the
/// browser's wasm (benches/README.md). The XML itself is parsed in [`ColladaReader::start`].
pub const SLICE_NUMBERS: usize = 200_000;

/// Reads the triangles of a COLLADA file, at most `max_triangles` of them: a
/// [`ColladaReader`] run to its end, so a file read whole and one read a slice per frame give
/// the same triangles or the same error.
pub fn read(bytes: &[u8], max_triangles: usize) -> Result<Triangles, ColladaError> {
    ColladaReader::start(bytes, max_triangles)?.finish()
}

/// A COLLADA file being read in steps, so that the page's thread is never held for the whole
/// of a big file (Universal Robots' meshes are 2 MB of numbers each): [`ColladaReader::start`]
/// parses the XML and checks its structure (every reference, input, accessor and count that
/// needs no numbers), each [`ColladaReader::step`] then parses a share of the numbers and, once
/// they are in, places a geometry instance at a time.
#[derive(Debug)]
pub struct ColladaReader {
    /// The number lists to parse, in file order.
    texts: Vec<NumberText>,
    /// The `<source>`s read by the primitives.
    sources: Vec<SourcePlan>,
    /// The instanced geometries.
    geometries: Vec<Vec<PrimitivePlan>>,
    /// Geometry (an index of `geometries`) and its node transform, in scene order.
    instances: Vec<(usize, Matrix4<f64>)>,
    max_triangles: usize,
    /// The first text not yet parsed whole.
    next_text: usize,
    /// The first instance not yet placed.
    next_instance: usize,
    /// Each source's vectors once made; each geometry's triangles once made.
    vectors: Vec<Option<Arc<Vec<Vector3<f64>>>>>,
    soups: Vec<Option<Soup>>,
    out: Triangles,
    /// Bytes of all texts, and of those parsed.
    text_bytes: usize,
    parsed_bytes: usize,
}

/// The whitespace-separated numbers of one element's text, parsed a share at a time.
#[derive(Debug)]
struct NumberText {
    text: String,
    /// The element, for errors (`float_array id="…"`).
    element: String,
    /// Counts (indices) or coordinates.
    counts: bool,
    /// Bytes of `text` parsed so far (always at a token's boundary).
    at: usize,
    floats: Vec<f64>,
    integers: Vec<usize>,
}

impl NumberText {
    fn new(node: Node, counts: bool) -> Self {
        let text = node.text().unwrap_or("").to_owned();
        Self { text, element: element_name(node), counts, at: 0, floats: Vec::new(), integers: Vec::new() }
    }

    fn done(&self) -> bool {
        self.at >= self.text.len()
    }

    /// Parses up to `budget` more numbers; returns how many it parsed.
    fn parse(&mut self, budget: usize) -> Result<usize, ColladaError> {
        let bytes = self.text.as_bytes();
        let mut parsed = 0;
        while parsed < budget {
            let Some(start) = bytes[self.at..].iter().position(|b| !b.is_ascii_whitespace()).map(|p| self.at + p)
            else {
                self.at = bytes.len();
                break;
            };
            let end = bytes[start..].iter().position(u8::is_ascii_whitespace).map_or(bytes.len(), |p| start + p);
            // (Whitespace is ASCII, so both ends lie on character boundaries.)
            let token = &self.text[start..end];
            let bad = || ColladaError::Malformed {
                element: self.element.clone(),
                problem: format!("'{}' is not a number", shorten(token)),
            };
            if self.counts {
                self.integers.push(token.parse().map_err(|_| bad())?);
            } else {
                self.floats.push(token.parse().map_err(|_| bad())?);
            }
            self.at = end;
            parsed += 1;
        }
        Ok(parsed)
    }
}

/// A `<source>` as its accessor reads its `<float_array>` (an index of the reader's texts).
#[derive(Debug)]
struct SourcePlan {
    array: usize,
    count: usize,
    stride: usize,
    offset: usize,
    components: [usize; 3],
    /// The accessor, for errors.
    accessor: String,
}

/// How a primitive's index lists make triangles.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Shape {
    /// `<triangles>`: three corners each.
    Triangles,
    /// `<polylist>`: polygons of `<vcount>` corners, fanned.
    Polylist,
    /// `<polygons>`, `<trifans>`: one fan per list.
    Fans,
    /// `<tristrips>`: one strip per list.
    Strips,
}

/// One primitive: its inputs resolved, its index lists waiting in the reader's texts.
#[derive(Debug)]
struct PrimitivePlan {
    shape: Shape,
    /// The primitive, for errors.
    element: String,
    /// Indices per corner.
    stride: usize,
    vertex_offset: usize,
    position: usize,
    /// The normals' source and their index's offset in a corner.
    normal: Option<(usize, usize)>,
    /// The `<p>` lists (texts).
    lists: Vec<usize>,
    /// `<polylist>`'s `<vcount>` (a text).
    vcount: Option<usize>,
}

impl ColladaReader {
    /// Parses the XML of `bytes` and checks everything that needs no numbers; the numbers are
    /// read by [`ColladaReader::step`]. At most `max_triangles` triangles are read.
    pub fn start(bytes: &[u8], max_triangles: usize) -> Result<Self, ColladaError> {
        let text = decode(bytes)?;
        // The XML parser recurses per nesting level: a hostile depth must not reach the stack's end.
        if let Some(message) = refuse_before_parsing(&text) {
            return Err(ColladaError::Xml(message));
        }
        let options = roxmltree::ParsingOptions { allow_dtd: false, nodes_limit: MAX_XML_NODES };
        let doc = Document::parse_with_options(&text, options).map_err(|e| ColladaError::Xml(e.to_string()))?;
        let root = doc.root_element();
        if root.tag_name().name() != "COLLADA" {
            return Err(ColladaError::NotCollada(root.tag_name().name().to_owned()));
        }
        let mut planner = Planner::new(&doc);
        let unit = planner.unit(root)?;
        let scale = Matrix4::new_scaling(unit);
        let mut found = planner.instances(root, scale)?;
        if found.is_empty() {
            found = planner.by_id.values().filter(|n| n.has_tag_name("geometry")).map(|n| (*n, scale)).collect();
            found.sort_by_key(|(n, _)| n.range().start);
        }
        let mut geometries: HashMap<usize, usize> = HashMap::new();
        let mut reader = Self {
            texts: Vec::new(),
            sources: Vec::new(),
            geometries: Vec::new(),
            instances: Vec::new(),
            max_triangles,
            next_text: 0,
            next_instance: 0,
            vectors: Vec::new(),
            soups: Vec::new(),
            out: Triangles::default(),
            text_bytes: 0,
            parsed_bytes: 0,
        };
        for (geometry, world) in found {
            let index = match geometries.get(&geometry.range().start) {
                Some(&i) => i,
                None => {
                    let primitives = planner.geometry(geometry, &mut reader)?;
                    reader.geometries.push(primitives);
                    geometries.insert(geometry.range().start, reader.geometries.len() - 1);
                    reader.geometries.len() - 1
                }
            };
            reader.instances.push((index, world));
        }
        reader.vectors = vec![None; reader.sources.len()];
        reader.soups = (0..reader.geometries.len()).map(|_| None).collect();
        reader.text_bytes = reader.texts.iter().map(|t| t.text.len()).sum();
        Ok(reader)
    }

    /// Parses up to `numbers` more numbers, or, once every number is in, places the next
    /// geometry instance (its corners count against `numbers`); `Ok(true)` once the file is
    /// read.
    pub fn step(&mut self, numbers: usize) -> Result<bool, ColladaError> {
        let mut budget = numbers.max(1);
        while budget > 0 {
            if let Some(text) = self.texts.get_mut(self.next_text) {
                let before = text.at;
                budget -= text.parse(budget)?.min(budget);
                self.parsed_bytes += text.at - before;
                if text.done() {
                    // (Its numbers are what is kept.)
                    text.text = String::new();
                    text.at = 0;
                    self.next_text += 1;
                }
                continue;
            }
            let Some(&(geometry, world)) = self.instances.get(self.next_instance) else { return Ok(true) };
            let soup = match self.soups[geometry].take() {
                Some(soup) => soup,
                None => self.soup(geometry)?,
            };
            if self.out.positions.len() / 3 + soup.positions.len() / 3 > self.max_triangles {
                return Err(ColladaError::TooManyTriangles { limit: self.max_triangles });
            }
            soup.place(&world, &mut self.out);
            self.next_instance += 1;
            budget = budget.saturating_sub(soup.positions.len().max(1));
            self.soups[geometry] = Some(soup);
        }
        Ok(self.next_text >= self.texts.len() && self.next_instance >= self.instances.len())
    }

    /// How much is read, 0 to 1 (parsing the numbers is most of it).
    pub fn fraction(&self) -> f32 {
        let parsed = self.parsed_bytes as f32 / self.text_bytes.max(1) as f32;
        let placed = self.next_instance as f32 / self.instances.len().max(1) as f32;
        0.8 * parsed + 0.2 * placed
    }

    /// The triangles, reading what is left first.
    pub fn finish(mut self) -> Result<Triangles, ColladaError> {
        while !self.step(usize::MAX)? {}
        Ok(self.out)
    }

    /// A source's vectors (its accessor's first three parameters, each element checked to lie
    /// inside the array), made once.
    fn vectors(&mut self, source: usize) -> Result<Arc<Vec<Vector3<f64>>>, ColladaError> {
        if let Some(Some(v)) = self.vectors.get(source) {
            return Ok(Arc::clone(v));
        }
        let plan = &self.sources[source];
        let data = &self.texts[plan.array].floats;
        let (count, stride, offset, c) = (plan.count, plan.stride, plan.offset, plan.components);
        let vectors = if count == 0 {
            Vec::new()
        } else {
            let last =
                (count - 1).checked_mul(stride).and_then(|x| x.checked_add(offset)).and_then(|x| x.checked_add(c[2]));
            if last.is_none_or(|last| last >= data.len()) {
                return Err(ColladaError::Malformed {
                    element: plan.accessor.clone(),
                    problem: format!(
                        "{count} elements of stride {stride} from {offset} run past the {} numbers of its array",
                        data.len()
                    ),
                });
            }
            (0..count)
                .map(|i| {
                    let base = offset + i * stride;
                    Vector3::new(data[base + c[0]], data[base + c[1]], data[base + c[2]])
                })
                .collect()
        };
        let vectors = Arc::new(vectors);
        self.vectors[source] = Some(Arc::clone(&vectors));
        Ok(vectors)
    }

    /// The triangles of one geometry in its own frame.
    fn soup(&mut self, geometry: usize) -> Result<Soup, ColladaError> {
        let mut soup = Soup { positions: Vec::new(), normals: Vec::new() };
        for k in 0..self.geometries[geometry].len() {
            let (position, normal) = {
                let p = &self.geometries[geometry][k];
                (p.position, p.normal)
            };
            let positions = self.vectors(position)?;
            let normals = match normal {
                Some((source, offset)) => Some((self.vectors(source)?, offset)),
                None => None,
            };
            let primitive = &self.geometries[geometry][k];
            primitive.triangles(&self.texts, &positions, normals.as_ref(), self.max_triangles, &mut soup)?;
        }
        Ok(soup)
    }
}

/// A triangle corner: its position and normal (NaN where the file gives none).
type Corner = (Vector3<f64>, Vector3<f64>);

impl PrimitivePlan {
    /// Appends the primitive's triangles to `soup`, every index checked.
    fn triangles(
        &self,
        texts: &[NumberText],
        positions: &[Vector3<f64>],
        normals: Option<&(Arc<Vec<Vector3<f64>>>, usize)>,
        max_triangles: usize,
        soup: &mut Soup,
    ) -> Result<(), ColladaError> {
        let bad = |problem: String| ColladaError::Malformed { element: self.element.clone(), problem };
        let stride = self.stride;
        let corner = |indices: &[usize], k: usize| -> Result<Corner, ColladaError> {
            let at = |offset: usize| {
                k.checked_mul(stride).and_then(|b| b.checked_add(offset)).and_then(|i| indices.get(i)).copied()
            };
            let i = at(self.vertex_offset).ok_or_else(|| bad("its index list ends inside a corner".into()))?;
            let p = *positions
                .get(i)
                .ok_or_else(|| bad(format!("position index {i} is past the {} positions", positions.len())))?;
            let n = match normals {
                None => Vector3::repeat(f64::NAN),
                Some((normals, offset)) => {
                    let j = at(*offset).ok_or_else(|| bad("its index list ends inside a corner".into()))?;
                    *normals
                        .get(j)
                        .ok_or_else(|| bad(format!("normal index {j} is past the {} normals", normals.len())))?
                }
            };
            Ok((p, n))
        };
        let push = |soup: &mut Soup, a: Corner, b: Corner, c: Corner| {
            if soup.positions.len() / 3 >= max_triangles {
                return Err(ColladaError::TooManyTriangles { limit: max_triangles });
            }
            for (p, n) in [a, b, c] {
                soup.positions.push(p);
                soup.normals.push(n);
            }
            Ok(())
        };
        // A fan over the corners `first..first + n` of an index list.
        let fan = |soup: &mut Soup, indices: &[usize], first: usize, n: usize| -> Result<(), ColladaError> {
            if n < 3 {
                return Ok(());
            }
            let a = corner(indices, first)?;
            let mut b = corner(indices, first + 1)?;
            for k in first + 2..first + n {
                let c = corner(indices, k)?;
                push(soup, a, b, c)?;
                b = c;
            }
            Ok(())
        };
        for &list in &self.lists {
            let indices = &texts[list].integers;
            let corners = indices.len() / stride;
            match self.shape {
                Shape::Triangles => {
                    for t in 0..corners / 3 {
                        fan(soup, indices, 3 * t, 3)?;
                    }
                }
                Shape::Polylist => {
                    let counts = self.vcount.map_or(&[][..], |v| &texts[v].integers[..]);
                    let mut first = 0usize;
                    for &n in counts {
                        let end = first
                            .checked_add(n)
                            .filter(|&e| e <= corners)
                            .ok_or_else(|| bad("its <vcount> needs more indices than <p> has".into()))?;
                        fan(soup, indices, first, n)?;
                        first = end;
                    }
                }
                Shape::Fans => fan(soup, indices, 0, corners)?,
                Shape::Strips => {
                    // Triangle k is corners k, k+1, k+2, every other one turned round.
                    for k in 0..corners.saturating_sub(2) {
                        let (a, b, c) = (corner(indices, k)?, corner(indices, k + 1)?, corner(indices, k + 2)?);
                        if k % 2 == 0 { push(soup, a, b, c)? } else { push(soup, b, a, c)? }
                    }
                }
            }
        }
        Ok(())
    }
}

/// What a primitive's `<input>` reads and where its index sits in each corner's group.
struct Input<'a, 'i> {
    semantic: &'a str,
    source: Node<'a, 'i>,
    offset: usize,
}

/// The structure pass of [`ColladaReader::start`]: resolves references over the parsed XML and
/// lists the number texts to parse.
struct Planner<'a, 'i> {
    /// Every element with an `id` (the first one where ids repeat).
    by_id: HashMap<&'a str, Node<'a, 'i>>,
    /// Sources and texts planned so far, by their element's position in the file.
    sources: HashMap<usize, usize>,
    texts: HashMap<usize, usize>,
}

impl<'a, 'i> Planner<'a, 'i> {
    fn new(doc: &'a Document<'i>) -> Self {
        let mut by_id = HashMap::new();
        for node in doc.descendants().filter(Node::is_element) {
            if let Some(id) = node.attribute("id") {
                by_id.entry(id).or_insert(node);
            }
        }
        Self { by_id, sources: HashMap::new(), texts: HashMap::new() }
    }

    fn resolve(&self, url: &str) -> Result<Node<'a, 'i>, ColladaError> {
        url.strip_prefix('#')
            .and_then(|id| self.by_id.get(id).copied())
            .ok_or_else(|| ColladaError::Unresolved(shorten(url)))
    }

    /// `<asset><unit meter="…">`: metres per file unit (1 when absent).
    fn unit(&self, root: Node) -> Result<f64, ColladaError> {
        let Some(unit) = child(root, "asset").and_then(|a| child(a, "unit")) else { return Ok(1.0) };
        let Some(meter) = unit.attribute("meter") else { return Ok(1.0) };
        match meter.trim().parse::<f64>() {
            Ok(m) if m.is_finite() && m > 0.0 => Ok(m),
            _ => Err(malformed(unit, format!("meter=\"{}\" is not a positive number", shorten(meter)))),
        }
    }
    /// The geometries the scene instances, each with its node's transform (times `base`).
    fn instances(
        &self,
        root: Node<'a, 'i>,
        base: Matrix4<f64>,
    ) -> Result<Vec<(Node<'a, 'i>, Matrix4<f64>)>, ColladaError> {
        let Some(scene) = child(root, "scene").and_then(|s| child(s, "instance_visual_scene")) else {
            return Ok(Vec::new());
        };
        let url = scene.attribute("url").unwrap_or("");
        let visual = self.resolve(url)?;
        if !visual.has_tag_name("visual_scene") {
            return Err(malformed(scene, format!("url=\"{}\" is not a visual_scene", shorten(url))));
        }
        let mut found = Vec::new();
        let mut stack: Vec<(Node, Matrix4<f64>, usize)> = children(visual, "node").map(|n| (n, base, 1)).collect();
        stack.reverse();
        while let Some((node, parent, depth)) = stack.pop() {
            if depth > MAX_NODE_DEPTH {
                return Err(malformed(
                    node,
                    format!("nodes nest deeper than {MAX_NODE_DEPTH} (an instance_node cycle?)"),
                ));
            }
            let world = parent * local_transform(node)?;
            let mut next = Vec::new();
            for c in node.children().filter(Node::is_element) {
                match c.tag_name().name() {
                    "node" => next.push((c, world, depth + 1)),
                    "instance_node" => {
                        let target = self.resolve(c.attribute("url").unwrap_or(""))?;
                        if !target.has_tag_name("node") {
                            return Err(malformed(c, "does not refer to a node"));
                        }
                        next.push((target, world, depth + 1));
                    }
                    "instance_geometry" => {
                        let geometry = self.resolve(c.attribute("url").unwrap_or(""))?;
                        if !geometry.has_tag_name("geometry") {
                            return Err(malformed(c, "does not refer to a geometry"));
                        }
                        found.push((geometry, world));
                    }
                    _ => {}
                }
            }
            stack.extend(next.into_iter().rev());
        }
        Ok(found)
    }

    /// The primitives of one `<geometry>`, their sources and texts added to `reader`.
    fn geometry(
        &mut self,
        geometry: Node<'a, 'i>,
        reader: &mut ColladaReader,
    ) -> Result<Vec<PrimitivePlan>, ColladaError> {
        let Some(mesh) = child(geometry, "mesh") else { return Ok(Vec::new()) };
        let mut primitives = Vec::new();
        for primitive in mesh.children().filter(Node::is_element) {
            let shape = match primitive.tag_name().name() {
                "triangles" => Shape::Triangles,
                "polylist" => Shape::Polylist,
                "polygons" | "trifans" => Shape::Fans,
                "tristrips" => Shape::Strips,
                _ => continue,
            };
            primitives.push(self.primitive(primitive, shape, reader)?);
        }
        Ok(primitives)
    }

    fn inputs(&self, primitive: Node<'a, 'i>) -> Result<Vec<Input<'a, 'i>>, ColladaError> {
        children(primitive, "input")
            .map(|i| {
                Ok(Input {
                    semantic: i.attribute("semantic").unwrap_or(""),
                    source: self.resolve(i.attribute("source").unwrap_or(""))?,
                    offset: count_attribute(i, "offset", 0)?,
                })
            })
            .collect()
    }

    fn primitive(
        &mut self,
        primitive: Node<'a, 'i>,
        shape: Shape,
        reader: &mut ColladaReader,
    ) -> Result<PrimitivePlan, ColladaError> {
        let inputs = self.inputs(primitive)?;
        let Some(vertex) = inputs.iter().find(|i| i.semantic == "VERTEX") else {
            return Err(malformed(primitive, "has no VERTEX input"));
        };
        if !vertex.source.has_tag_name("vertices") {
            return Err(malformed(primitive, "its VERTEX input does not refer to <vertices>"));
        }
        let vertex_inputs = self.inputs(vertex.source)?;
        let Some(position) = vertex_inputs.iter().find(|i| i.semantic == "POSITION") else {
            return Err(malformed(vertex.source, "has no POSITION input"));
        };
        let position = self.source(position.source, reader)?;
        // Normals: the primitive's own NORMAL input, else one inside <vertices> (indexed like
        // the positions).
        let normal = match inputs.iter().find(|i| i.semantic == "NORMAL") {
            Some(n) => Some((self.source(n.source, reader)?, n.offset)),
            None => match vertex_inputs.iter().find(|i| i.semantic == "NORMAL") {
                Some(n) => Some((self.source(n.source, reader)?, vertex.offset)),
                None => None,
            },
        };
        let stride = inputs
            .iter()
            .map(|i| i.offset)
            .max()
            .unwrap_or(0)
            .checked_add(1)
            .ok_or_else(|| malformed(primitive, "offset too large"))?;
        let (lists, vcount) = match shape {
            Shape::Triangles | Shape::Polylist => match child(primitive, "p") {
                None => (Vec::new(), None),
                Some(p) => {
                    let vcount = match (shape, child(primitive, "vcount")) {
                        (Shape::Polylist, None) => return Err(malformed(primitive, "has no <vcount>")),
                        (Shape::Polylist, Some(v)) => Some(self.text(v, true, reader)),
                        _ => None,
                    };
                    (vec![self.text(p, true, reader)], vcount)
                }
            },
            // One polygon per <p>; a <ph>'s outer loop is its <p> (holes are not cut).
            Shape::Fans => {
                let loops = primitive
                    .children()
                    .filter(|c| c.has_tag_name("p"))
                    .chain(children(primitive, "ph").filter_map(|ph| child(ph, "p")));
                (loops.map(|p| self.text(p, true, reader)).collect(), None)
            }
            Shape::Strips => (children(primitive, "p").map(|p| self.text(p, true, reader)).collect(), None),
        };
        Ok(PrimitivePlan {
            shape,
            element: element_name(primitive),
            stride,
            vertex_offset: vertex.offset,
            position,
            normal,
            lists,
            vcount,
        })
    }

    /// The index in `reader` of an element's number text, added the first time.
    fn text(&mut self, node: Node<'a, 'i>, counts: bool, reader: &mut ColladaReader) -> usize {
        *self.texts.entry(node.range().start).or_insert_with(|| {
            reader.texts.push(NumberText::new(node, counts));
            reader.texts.len() - 1
        })
    }

    /// The index in `reader` of a `<source>`, checked as far as it can be without its numbers
    /// and added the first time.
    fn source(&mut self, source: Node<'a, 'i>, reader: &mut ColladaReader) -> Result<usize, ColladaError> {
        if let Some(&i) = self.sources.get(&source.range().start) {
            return Ok(i);
        }
        if !source.has_tag_name("source") {
            return Err(malformed(source, "is used as a <source>"));
        }
        let Some(accessor) = child(source, "technique_common").and_then(|t| child(t, "accessor")) else {
            return Err(malformed(source, "has no <technique_common><accessor>"));
        };
        let array = match accessor.attribute("source") {
            Some(url) => self.resolve(url)?,
            None => child(source, "float_array").ok_or_else(|| malformed(source, "has no <float_array>"))?,
        };
        if !array.has_tag_name("float_array") {
            return Err(malformed(accessor, "does not read a <float_array>"));
        }
        let count = count_attribute(accessor, "count", 0)?;
        let stride = count_attribute(accessor, "stride", 1)?;
        let offset = count_attribute(accessor, "offset", 0)?;
        // The components: the named <param>s (an unnamed one is a gap), else the first ones.
        let params: Vec<Node> = children(accessor, "param").collect();
        let named: Vec<usize> =
            params.iter().enumerate().filter(|(_, p)| p.attribute("name").is_some()).map(|(k, _)| k).collect();
        let components = if named.len() >= 3 {
            [named[0], named[1], named[2]]
        } else if params.len() >= 3 || params.is_empty() {
            [0, 1, 2]
        } else {
            return Err(malformed(accessor, format!("has {} parameters; a position or normal needs 3", params.len())));
        };
        if stride < components[2] + 1 {
            return Err(malformed(accessor, format!("stride {stride} is shorter than its 3 components")));
        }
        let array = self.text(array, false, reader);
        reader.sources.push(SourcePlan { array, count, stride, offset, components, accessor: element_name(accessor) });
        self.sources.insert(source.range().start, reader.sources.len() - 1);
        Ok(reader.sources.len() - 1)
    }
}

/// The text of the file: UTF-8 (a byte-order mark is dropped) or UTF-16 with its mark.
fn decode(bytes: &[u8]) -> Result<String, ColladaError> {
    let utf16 = |big: bool| {
        let units: Vec<u16> = bytes[2..]
            .chunks_exact(2)
            .map(|c| if big { u16::from_be_bytes([c[0], c[1]]) } else { u16::from_le_bytes([c[0], c[1]]) })
            .collect();
        String::from_utf16(&units).map_err(|_| ColladaError::Encoding)
    };
    match bytes {
        [0xEF, 0xBB, 0xBF, rest @ ..] => {
            std::str::from_utf8(rest).map(str::to_owned).map_err(|_| ColladaError::Encoding)
        }
        [0xFF, 0xFE, ..] => utf16(false),
        [0xFE, 0xFF, ..] => utf16(true),
        _ => std::str::from_utf8(bytes).map(str::to_owned).map_err(|_| ColladaError::Encoding),
    }
}

fn malformed(node: Node, problem: impl Into<String>) -> ColladaError {
    ColladaError::Malformed { element: element_name(node), problem: problem.into() }
}

/// An element as errors name it: its tag, and its id where it has one.
fn element_name(node: Node) -> String {
    match node.attribute("id") {
        Some(id) => format!("{} id=\"{id}\"", node.tag_name().name()),
        None => node.tag_name().name().to_owned(),
    }
}

fn children<'a, 'i>(node: Node<'a, 'i>, tag: &'a str) -> impl Iterator<Item = Node<'a, 'i>> + 'a {
    node.children().filter(move |c| c.has_tag_name(tag))
}

fn child<'a, 'i>(node: Node<'a, 'i>, tag: &'a str) -> Option<Node<'a, 'i>> {
    children(node, tag).next()
}

/// Exactly `N` numbers (a node transform's).
fn fixed<const N: usize>(node: Node) -> Result<[f64; N], ColladaError> {
    let mut text = NumberText::new(node, false);
    text.parse(usize::MAX)?;
    text.floats.try_into().map_err(|v: Vec<f64>| malformed(node, format!("has {} numbers, not {N}", v.len())))
}

fn shorten(token: &str) -> String {
    token.chars().take(24).collect()
}

/// An unsigned attribute, `default` when absent.
fn count_attribute(node: Node, name: &str, default: usize) -> Result<usize, ColladaError> {
    match node.attribute(name) {
        None => Ok(default),
        Some(v) => v.trim().parse().map_err(|_| malformed(node, format!("{name}=\"{}\" is not a count", shorten(v)))),
    }
}

/// A geometry's triangles in its own frame: one position per corner and a normal per corner
/// (NaN where the file gives none: flat normals are made after placing).
#[derive(Debug)]
struct Soup {
    positions: Vec<Vector3<f64>>,
    normals: Vec<Vector3<f64>>,
}

impl Soup {
    /// Appends the triangles moved by `world` (an affine transform).
    fn place(&self, world: &Matrix4<f64>, out: &mut Triangles) {
        let linear: Matrix3<f64> = world.fixed_view::<3, 3>(0, 0).into_owned();
        let translation: Vector3<f64> = world.fixed_view::<3, 1>(0, 3).into_owned();
        // Normals move by the inverse transpose; a singular transform flattens the mesh, where
        // the file's normals mean nothing and flat ones are used.
        let normal_map = linear.try_inverse().map(|m| m.transpose());
        let mirrored = linear.determinant() < 0.0;
        for (corners, normals) in self.positions.chunks_exact(3).zip(self.normals.chunks_exact(3)) {
            let p: [Vector3<f64>; 3] = [0, 1, 2].map(|k| linear * corners[k] + translation);
            let flat = flat_normal(&p);
            let n: [Vector3<f64>; 3] = [0, 1, 2].map(|k| match &normal_map {
                Some(m) if normals[k].iter().all(|x| x.is_finite()) => {
                    let n = m * normals[k];
                    let len = n.norm();
                    if len > 0.0 && len.is_finite() { n / len } else { flat }
                }
                _ => flat,
            });
            let order = if mirrored { [0, 2, 1] } else { [0, 1, 2] };
            for k in order {
                out.positions.push([p[k].x as f32, p[k].y as f32, p[k].z as f32]);
                out.normals.push([n[k].x as f32, n[k].y as f32, n[k].z as f32]);
            }
        }
    }
}

/// The unit normal of a triangle (counter-clockwise), `+z` for a degenerate one. (For a
/// mirroring transform the corners are swapped afterwards, which turns this the right way.)
fn flat_normal(p: &[Vector3<f64>; 3]) -> Vector3<f64> {
    let n = (p[1] - p[0]).cross(&(p[2] - p[0]));
    let len = n.norm();
    if len > 0.0 && len.is_finite() { n / len } else { Vector3::z() }
}

/// A node's own transform: its transform elements multiplied in document order.
fn local_transform(node: Node) -> Result<Matrix4<f64>, ColladaError> {
    let mut m = Matrix4::<f64>::identity();
    for t in node.children().filter(Node::is_element) {
        let step = match t.tag_name().name() {
            "matrix" => {
                let v = fixed::<16>(t)?;
                Matrix4::from_row_slice(&v)
            }
            "translate" => {
                let [x, y, z] = fixed::<3>(t)?;
                Matrix4::new_translation(&Vector3::new(x, y, z))
            }
            "scale" => {
                let [x, y, z] = fixed::<3>(t)?;
                Matrix4::new_nonuniform_scaling(&Vector3::new(x, y, z))
            }
            "rotate" => {
                let [x, y, z, degrees] = fixed::<4>(t)?;
                let axis = Vector3::new(x, y, z);
                match nalgebra::Unit::try_new(axis, 0.0) {
                    Some(axis) => nalgebra::Rotation3::from_axis_angle(&axis, degrees.to_radians()).to_homogeneous(),
                    None => Matrix4::identity(),
                }
            }
            "lookat" => {
                // Eye, interest point, up: the camera frame (x right, y up, looking down −z).
                let v = fixed::<9>(t)?;
                let eye = Vector3::new(v[0], v[1], v[2]);
                let dir = (Vector3::new(v[3], v[4], v[5]) - eye).normalize();
                let up = Vector3::new(v[6], v[7], v[8]).normalize();
                let right = dir.cross(&up).normalize();
                let up = right.cross(&dir);
                let mut m = Matrix4::identity();
                m.fixed_view_mut::<3, 1>(0, 0).copy_from(&right);
                m.fixed_view_mut::<3, 1>(0, 1).copy_from(&up);
                m.fixed_view_mut::<3, 1>(0, 2).copy_from(&-dir);
                m.fixed_view_mut::<3, 1>(0, 3).copy_from(&eye);
                m
            }
            _ => continue,
        };
        m *= step;
    }
    if m.iter().all(|x| x.is_finite()) { Ok(m) } else { Err(malformed(node, "its transform is not finite")) }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dae(body: &str) -> String {
        format!(
            r##"<?xml version="1.0"?><COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">{body}</COLLADA>"##
        )
    }

    /// A unit square in z = 0 as one quad (polylist) with +z normals, instanced by `node`.
    fn square(node: &str, unit: &str) -> String {
        dae(&format!(
            r##"<asset><unit meter="{unit}"/></asset>
            <library_geometries><geometry id="g"><mesh>
              <source id="pos"><float_array id="pa" count="12">0 0 0 1 0 0 1 1 0 0 1 0</float_array>
                <technique_common><accessor source="#pa" count="4" stride="3">
                  <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
                </accessor></technique_common></source>
              <source id="nor"><float_array id="na" count="3">0 0 1</float_array>
                <technique_common><accessor source="#na" count="1" stride="3">
                  <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
                </accessor></technique_common></source>
              <vertices id="v"><input semantic="POSITION" source="#pos"/></vertices>
              <polylist count="1"><input semantic="VERTEX" source="#v" offset="0"/>
                <input semantic="NORMAL" source="#nor" offset="1"/>
                <vcount>4</vcount><p>0 0 1 0 2 0 3 0</p></polylist>
            </mesh></geometry></library_geometries>
            <library_visual_scenes><visual_scene id="s">{node}</visual_scene></library_visual_scenes>
            <scene><instance_visual_scene url="#s"/></scene>"##
        ))
    }

    /// `text` read a number (or an instance) per step: the same triangles, or the same error, as
    /// read whole.
    fn read_a_number_a_step(text: &[u8], max_triangles: usize) -> Result<Triangles, ColladaError> {
        let mut reader = ColladaReader::start(text, max_triangles)?;
        while !reader.step(1)? {}
        reader.finish()
    }

    #[test]
    fn read_in_steps_is_read_whole() {
        let files = [
            square(r##"<node><instance_geometry url="#g"/></node>"##, "1"),
            square(
                r##"<node id="a"><instance_geometry url="#g"/></node>
                <node><translate>0 0 5</translate><instance_node url="#a"/></node>"##,
                "0.01",
            ),
            square("", "1"),
        ];
        for text in &files {
            let whole = read(text.as_bytes(), 100).unwrap();
            assert!(!whole.positions.is_empty());
            assert_eq!(read_a_number_a_step(text.as_bytes(), 100).unwrap(), whole);
        }
        // Numbers are parsed a budget at a time: the quad's 12 + 3 coordinates, its 1 count and
        // 8 indices take 24 one-number steps, and placing its one instance another.
        let mut reader = ColladaReader::start(files[0].as_bytes(), 100).unwrap();
        let mut steps = 1;
        while !reader.step(1).unwrap() {
            steps += 1;
        }
        assert_eq!(steps, 25);
    }

    #[test]
    fn a_quad_becomes_two_triangles_with_its_normals() {
        let t = read(square(r##"<node><instance_geometry url="#g"/></node>"##, "1").as_bytes(), 100).unwrap();
        assert_eq!(
            t.positions,
            vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]]
        );
        assert_eq!(t.normals, vec![[0.0, 0.0, 1.0]; 6]);
    }

    #[test]
    fn node_transforms_unit_and_nesting_place_the_geometry() {
        // Outer node: translate (10, 0, 0); inner: rotate 90° about z. The unit is centimetres.
        let node = r##"<node><translate>10 0 0</translate>
            <node><rotate>0 0 1 90</rotate><instance_geometry url="#g"/></node></node>"##;
        let t = read(square(node, "0.01").as_bytes(), 100).unwrap();
        // Corner (1, 0, 0) → rotated (0, 1, 0) → translated (10, 1, 0) → ×0.01.
        let p = t.positions[1];
        assert!((p[0] - 0.1).abs() < 1e-7 && (p[1] - 0.01).abs() < 1e-7 && p[2].abs() < 1e-7, "{p:?}");
        // A rotation about z leaves the +z normal alone.
        assert!((t.normals[1][2] - 1.0).abs() < 1e-7);
    }

    #[test]
    fn a_mirror_keeps_triangles_facing_out_and_normals_turn() {
        let node = r##"<node><scale>1 1 -1</scale><rotate>1 0 0 180</rotate><instance_geometry url="#g"/></node>"##;
        let t = read(square(node, "1").as_bytes(), 100).unwrap();
        // scale z −1 after a half turn about x: y is flipped, the normal ends at +z again and
        // the winding is swapped so the triangle still faces its normal.
        for (tri, n) in t.positions.chunks(3).zip(t.normals.chunks(3)) {
            let [a, b, c] = [tri[0], tri[1], tri[2]].map(|p| Vector3::new(p[0] as f64, p[1] as f64, p[2] as f64));
            let face = (b - a).cross(&(c - a)).normalize();
            let normal = Vector3::new(n[0][0] as f64, n[0][1] as f64, n[0][2] as f64);
            assert!((face - normal).norm() < 1e-6, "{face} vs {normal}");
        }
    }

    #[test]
    fn twice_instanced_is_drawn_twice_and_instance_node_works() {
        let node = r##"<node id="a"><instance_geometry url="#g"/></node>
            <node><translate>0 0 5</translate><instance_node url="#a"/></node>"##;
        let t = read(square(node, "1").as_bytes(), 100).unwrap();
        assert_eq!(t.positions.len(), 12);
        assert_eq!(t.positions[6][2], 5.0);
    }

    #[test]
    fn malformed_files_are_errors_not_panics() {
        let ok = square(r##"<node><instance_geometry url="#g"/></node>"##, "1");
        let cases = [
            (ok.replace(r#"count="4" stride="3""#, r#"count="5" stride="3""#), "run past"),
            (ok.replace("0 0 1 0 2 0 3 0", "0 0 1 0 2 0 9 0"), "position index 9"),
            (ok.replace("0 0 1 0 2 0 3 0", "0 0 1 0 2 0 3 7"), "normal index 7"),
            (ok.replace("<vcount>4", "<vcount>5"), "vcount"),
            (ok.replace(r##"url="#g""##, r##"url="#nothing""##), "refers to nothing"),
            (ok.replace("0 0 0 1 0 0", "0 0 0 1 zero 0"), "not a number"),
            (ok.replace(r#"meter="1""#, r#"meter="-1""#), "positive"),
            (ok.replace(r#"stride="3">"#, r#"stride="18446744073709551615">"#), "run past"),
            (ok.replace(r#"count="4" stride="3""#, r#"count="18446744073709551615" stride="3""#), "run past"),
            (ok.replace(r#"offset="1""#, r#"offset="18446744073709551615""#), "offset"),
            (ok.replace("<COLLADA", "<X").replace("</COLLADA>", "</X>"), "not a COLLADA"),
            (ok[..ok.len() / 2].to_owned(), "not XML"),
        ];
        for (text, expect) in cases {
            let err = read(text.as_bytes(), 100).unwrap_err();
            assert!(err.to_string().contains(expect), "{expect}: {err}");
            assert_eq!(read_a_number_a_step(text.as_bytes(), 100).unwrap_err(), err);
        }
        assert!(matches!(read(ok.as_bytes(), 1), Err(ColladaError::TooManyTriangles { limit: 1 })));
        assert!(matches!(read(&[0xFF, 0x00, 0xD8], 10), Err(ColladaError::Encoding)));
    }

    #[test]
    fn deep_or_huge_xml_is_refused_before_parsing() {
        let deep = dae(&format!("{}{}", "<node>".repeat(100_000), "</node>".repeat(100_000)));
        let err = read(deep.as_bytes(), 100).unwrap_err().to_string();
        assert!(err.contains("nest more than 256 deep"), "{err}");
        let many = dae(&"<extra/>".repeat(9_000_000));
        let err = read(many.as_bytes(), 100).unwrap_err().to_string();
        assert!(err.contains("nodes limit"), "{err}");
    }

    #[test]
    fn an_instance_node_cycle_is_refused() {
        let node = r##"<node id="a"><instance_node url="#b"/></node><node id="b"><instance_node url="#a"/></node>"##;
        let err = read(square(node, "1").as_bytes(), 100).unwrap_err().to_string();
        assert!(err.contains("deeper than 256"), "{err}");
    }

    #[test]
    fn utf16_and_a_scene_without_instances() {
        let text = square("", "1");
        let mut bytes = vec![0xFF, 0xFE];
        bytes.extend(text.encode_utf16().flat_map(u16::to_le_bytes));
        let t = read(&bytes, 100).unwrap();
        assert_eq!(t.positions.len(), 6, "the uninstanced geometry is drawn");
    }
}

//! What a screen reader is given on the web: egui's AccessKit tree turned into the elements of a
//! parallel DOM (ARIA roles, names, values and states), in document order. Pure data, so the
//! mapping is tested natively; `web_mirror` puts it in the page.
//!
//! Every string here comes from the app's widgets (and through them from lesson files and
//! URDFs): the mirror sets it as text or as an attribute value, never as markup.

use std::collections::HashMap;

use eframe::egui::accesskit::{self, Action, Live, Node, NodeId, Role, Toggled, TreeUpdate};

/// How the mirror element answers keys and clicks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Control {
    /// Text or a container: nothing to operate.
    None,
    /// Enter, Space and a click press it (buttons, check boxes, radio buttons, tabs, combo boxes,
    /// links, options).
    Press,
    /// Arrow keys step it, Shift finer, PageUp/PageDown coarser, Home/End to its limits.
    Slider {
        /// The value now.
        now: f64,
        /// The lower limit.
        min: f64,
        /// The upper limit.
        max: f64,
        /// The step of one arrow key, when the widget has one.
        step: Option<f64>,
    },
    /// A text field: what is typed replaces the widget's text.
    Text,
    /// A focusable region that takes the keys itself (the 3-D view): they go to egui.
    Keys,
}

/// One element of the mirror.
#[derive(Debug, Clone, PartialEq)]
pub struct Element {
    /// The AccessKit node it stands for.
    pub id: NodeId,
    /// The HTML tag (`div`, `p`, `input`, `h2`, …).
    pub tag: &'static str,
    /// ARIA attributes and `role`, as (name, value).
    pub attributes: Vec<(&'static str, String)>,
    /// Its text content (a leaf's words), if any.
    pub text: Option<String>,
    /// A text field's value (the `value` property).
    pub value: Option<String>,
    /// Reached by Tab (`tabindex="0"`).
    pub focusable: bool,
    /// Where it is, in CSS pixels from the canvas's top left: x, y, width, height.
    pub bounds: [f64; 4],
    /// How it is operated.
    pub control: Control,
    /// The elements inside it.
    pub children: Vec<NodeId>,
}

impl Element {
    /// The value of attribute `name`, if set.
    pub fn attribute(&self, name: &str) -> Option<&str> {
        self.attributes.iter().find(|(n, _)| *n == name).map(|(_, v)| v.as_str())
    }
}

/// Node ids to places in a list (the one map type of the mirror: one copy of its code in the
/// web bundle).
pub type Index = HashMap<NodeId, usize>;

/// The mirror of one tree update: its elements in document order (depth first from the root),
/// where each one is, its parent, and the focused node.
#[derive(Debug, Clone, Default)]
pub struct Mirror {
    /// Every element, in document order (the root first).
    pub elements: Vec<Element>,
    /// Where each node's element is in `elements`.
    pub index: Index,
    /// Each element's parent (its place in `elements`), `None` for the root.
    pub parents: Vec<Option<usize>>,
    /// The node egui has focused (the root when none).
    pub focus: Option<NodeId>,
}

impl Mirror {
    /// The mirror of a whole tree (egui sends every node each pass).
    pub fn from_update(update: &TreeUpdate) -> Self {
        let by_id: Index = update.nodes.iter().enumerate().map(|(i, (id, _))| (*id, i)).collect();
        let node = |id: &NodeId| by_id.get(id).map(|&i| &update.nodes[i].1);
        let root = update.tree.as_ref().map(|t| t.root).or_else(|| update.nodes.first().map(|(id, _)| *id));
        let mut out = Self { focus: Some(update.focus), ..Self::default() };
        let mut stack: Vec<(NodeId, Option<usize>)> = root.into_iter().map(|r| (r, None)).collect();
        while let Some((id, parent)) = stack.pop() {
            let Some(n) = node(&id) else { continue };
            if n.role() == Role::TextRun || out.index.contains_key(&id) {
                continue;
            }
            let e = element(id, n, &node);
            let at = out.elements.len();
            stack.extend(e.children.iter().rev().map(|c| (*c, Some(at))));
            out.index.insert(id, at);
            out.parents.push(parent);
            out.elements.push(e);
        }
        out
    }

    /// The element of node `id`.
    pub fn get(&self, id: NodeId) -> Option<&Element> {
        self.index.get(&id).map(|&i| &self.elements[i])
    }
}

/// The accessible name of `node`: its label, else the text of the nodes that label it.
pub fn name_of<'a>(node: &Node, nodes: &impl Fn(&NodeId) -> Option<&'a Node>) -> Option<String> {
    if let Some(label) = node.label().filter(|l| !l.trim().is_empty()) {
        return Some(label.to_owned());
    }
    let from: Vec<String> = node
        .labelled_by()
        .iter()
        .filter_map(nodes)
        .filter_map(|n| n.label().or(n.value()).map(str::to_owned))
        .collect();
    (!from.is_empty()).then(|| from.join(" "))
}

/// A number as ARIA values carry it (shortest round trip).
fn number(x: f64) -> String {
    format!("{x}")
}

fn element<'a>(id: NodeId, node: &Node, nodes: &impl Fn(&NodeId) -> Option<&'a Node>) -> Element {
    let role = node.role();
    let name = name_of(node, nodes);
    let mut attributes: Vec<(&'static str, String)> = Vec::new();
    let mut text = None;
    let mut value = None;
    let mut tag = "div";
    let mut control = Control::None;
    let pressable = node.supports_action(Action::Click);
    let aria_role: Option<&'static str> = match role {
        Role::Button | Role::DefaultButton => {
            control = Control::Press;
            if let Some(t) = node.toggled() {
                attributes.push(("aria-pressed", toggled(t).to_owned()));
            }
            Some("button")
        }
        Role::CheckBox | Role::Switch => {
            control = Control::Press;
            attributes.push(("aria-checked", node.toggled().map_or("false", toggled).to_owned()));
            Some(if role == Role::Switch { "switch" } else { "checkbox" })
        }
        Role::RadioButton => {
            control = Control::Press;
            attributes.push(("aria-checked", node.toggled().map_or("false", toggled).to_owned()));
            Some("radio")
        }
        Role::Slider | Role::SpinButton | Role::ScrollBar | Role::Splitter => {
            let now = node.numeric_value().unwrap_or(0.0);
            let min = node.min_numeric_value().unwrap_or(f64::NEG_INFINITY);
            let max = node.max_numeric_value().unwrap_or(f64::INFINITY);
            attributes.push(("aria-valuenow", number(now)));
            if min.is_finite() {
                attributes.push(("aria-valuemin", number(min)));
            }
            if max.is_finite() {
                attributes.push(("aria-valuemax", number(max)));
            }
            attributes.push(("aria-valuetext", node.value().map_or_else(|| number(now), str::to_owned)));
            if node.supports_action(Action::SetValue) {
                control = Control::Slider { now, min, max, step: node.numeric_value_step() };
            }
            Some(match role {
                Role::SpinButton => "spinbutton",
                Role::ScrollBar => "scrollbar",
                Role::Splitter => "separator",
                _ => "slider",
            })
        }
        Role::TextInput
        | Role::MultilineTextInput
        | Role::SearchInput
        | Role::EmailInput
        | Role::NumberInput
        | Role::PasswordInput
        | Role::PhoneNumberInput
        | Role::UrlInput
        | Role::DateInput
        | Role::DateTimeInput
        | Role::TimeInput => {
            tag = "input";
            control = Control::Text;
            value = Some(node.value().unwrap_or_default().to_owned());
            if let Some(p) = node.placeholder() {
                attributes.push(("placeholder", p.to_owned()));
            }
            None
        }
        Role::ComboBox | Role::EditableComboBox => {
            control = Control::Press;
            attributes.push(("aria-expanded", node.is_expanded().unwrap_or(false).to_string()));
            attributes.push(("aria-haspopup", "listbox".to_owned()));
            text = node.value().map(str::to_owned);
            Some("combobox")
        }
        Role::Tab => {
            control = Control::Press;
            attributes.push(("aria-selected", node.is_selected().unwrap_or(false).to_string()));
            Some("tab")
        }
        Role::TabList => Some("tablist"),
        Role::TabPanel => Some("tabpanel"),
        Role::ListBox => Some("listbox"),
        Role::ListBoxOption | Role::MenuListOption => {
            control = Control::Press;
            let selected = node.is_selected().or_else(|| node.toggled().map(|t| t == Toggled::True));
            attributes.push(("aria-selected", selected.unwrap_or(false).to_string()));
            Some("option")
        }
        Role::Menu | Role::MenuBar => Some("menu"),
        Role::MenuItem => {
            control = Control::Press;
            Some("menuitem")
        }
        Role::Link => {
            control = Control::Press;
            Some("link")
        }
        Role::Heading => {
            let level = node.level().unwrap_or(2).clamp(1, 6);
            tag = ["h1", "h2", "h3", "h4", "h5", "h6"][level - 1];
            text = name.clone().or_else(|| node.value().map(str::to_owned));
            None
        }
        Role::Label | Role::Paragraph => {
            // Text (egui's labels take clicks for selecting text: not a control).
            tag = if role == Role::Paragraph { "p" } else { "div" };
            text = node.value().or(node.label()).map(str::to_owned);
            None
        }
        Role::Table | Role::Grid => Some("table"),
        Role::Row => Some("row"),
        Role::Cell | Role::GridCell => {
            text = node.value().map(str::to_owned);
            Some("cell")
        }
        Role::RowHeader => {
            text = node.value().map(str::to_owned);
            Some("rowheader")
        }
        Role::ColumnHeader => {
            text = node.value().map(str::to_owned);
            if pressable {
                control = Control::Press;
            }
            Some("columnheader")
        }
        Role::ProgressIndicator | Role::Meter => {
            if let Some(now) = node.numeric_value() {
                attributes.push(("aria-valuenow", number(now)));
                attributes.push(("aria-valuemin", number(node.min_numeric_value().unwrap_or(0.0))));
                attributes.push(("aria-valuemax", number(node.max_numeric_value().unwrap_or(1.0))));
            }
            if let Some(v) = node.value() {
                attributes.push(("aria-valuetext", v.to_owned()));
            }
            Some(if role == Role::Meter { "meter" } else { "progressbar" })
        }
        Role::Status | Role::Alert => {
            text = node.value().map(str::to_owned);
            Some(if role == Role::Status { "status" } else { "alert" })
        }
        Role::Dialog | Role::AlertDialog => {
            if name.is_none() {
                attributes.push(("aria-label", "pop-up".to_owned()));
            }
            Some("dialog")
        }
        Role::Tooltip => Some("tooltip"),
        Role::Image => Some("img"),
        Role::Application => {
            control = Control::Keys;
            Some("application")
        }
        Role::Region | Role::Pane if name.is_some() => Some("region"),
        Role::Group | Role::GenericContainer if name.is_some() => Some("group"),
        Role::Main => Some("main"),
        _ => {
            if pressable {
                control = Control::Press;
                Some("button")
            } else if name.is_some() {
                // A named container (aria-label is not allowed on a plain div).
                Some("group")
            } else {
                None
            }
        }
    };
    if let Some(r) = aria_role {
        attributes.insert(0, ("role", r.to_owned()));
    }
    if let Some(name) = &name
        && text.as_deref() != Some(name.as_str())
        && !matches!(role, Role::Label | Role::Paragraph | Role::Heading)
    {
        attributes.push(("aria-label", name.clone()));
    }
    if let Some(d) = node.description() {
        attributes.push(("aria-description", d.to_owned()));
    }
    if let Some(shortcut) = node.keyboard_shortcut() {
        attributes.push(("aria-keyshortcuts", shortcut.to_owned()));
    }
    if let Some(live) = node.live()
        && live != Live::Off
    {
        attributes.push(("aria-live", if live == Live::Assertive { "assertive" } else { "polite" }.to_owned()));
    }
    if let Some(d) = node.role_description() {
        attributes.push(("aria-roledescription", d.to_owned()));
    }
    let disabled = node.is_disabled();
    if disabled {
        attributes.push(("aria-disabled", "true".to_owned()));
    }
    // Tab stops are the controls only (egui lets every selectable label take the focus).
    let focusable = !disabled && control != Control::None;
    // A node with no pixels of its own (a table row, the live region) has no finite bounds: it
    // sits at the canvas's corner, and its children where they are.
    let bounds = node
        .bounds()
        .filter(|b: &accesskit::Rect| [b.x0, b.y0, b.x1, b.y1].iter().all(|v| v.is_finite()))
        .map_or([0.0; 4], |b| [b.x0, b.y0, (b.x1 - b.x0).max(0.0), (b.y1 - b.y0).max(0.0)]);
    let children =
        node.children().iter().copied().filter(|c| nodes(c).is_none_or(|n| n.role() != Role::TextRun)).collect();
    Element { id, tag, attributes, text, value, focusable, bounds, control, children }
}

fn toggled(t: Toggled) -> &'static str {
    match t {
        Toggled::True => "true",
        Toggled::False => "false",
        Toggled::Mixed => "mixed",
    }
}

/// The value a slider takes for `key` (`ArrowUp`, `PageDown`, `Home`, …): an arrow steps by
/// the widget's step (else 1/100 of its range, else 0.01), Shift by a tenth of that,
/// PageUp/PageDown by ten steps; Home and End go to the limits. `None` for other keys.
pub fn slider_key(key: &str, shift: bool, now: f64, min: f64, max: f64, step: Option<f64>) -> Option<f64> {
    let span = max - min;
    let base = step.filter(|s| *s > 0.0).unwrap_or(if span.is_finite() && span > 0.0 { span / 100.0 } else { 0.01 });
    let step = if shift { base / 10.0 } else { base };
    let target = match key {
        "ArrowUp" | "ArrowRight" => now + step,
        "ArrowDown" | "ArrowLeft" => now - step,
        "PageUp" => now + 10.0 * step,
        "PageDown" => now - 10.0 * step,
        "Home" if min.is_finite() => min,
        "End" if max.is_finite() => max,
        _ => return None,
    };
    Some(target.max(min).min(max))
}

#[cfg(test)]
mod tests {
    use super::*;
    use eframe::egui::accesskit::{TreeId, TreeInfo};

    fn update(nodes: Vec<(u64, Node)>, focus: u64) -> TreeUpdate {
        TreeUpdate {
            nodes: nodes.into_iter().map(|(id, n)| (NodeId(id), n)).collect(),
            tree: Some(TreeInfo::new(NodeId(1))),
            tree_id: TreeId::ROOT,
            focus: NodeId(focus),
        }
    }

    #[test]
    fn a_slider_becomes_an_aria_slider_with_its_value_and_limits() {
        let mut root = Node::new(Role::Window);
        root.set_children(vec![NodeId(2), NodeId(3)]);
        let mut slider = Node::new(Role::Slider);
        slider.set_label("shoulder_pan");
        slider.set_numeric_value(0.3);
        slider.set_min_numeric_value(-3.0);
        slider.set_max_numeric_value(3.0);
        slider.set_value("shoulder_pan 0.30 rad");
        slider.add_action(Action::SetValue);
        slider.add_action(Action::Focus);
        let mut button = Node::new(Role::Button);
        button.set_label("next step");
        button.add_action(Action::Click);
        button.set_disabled();
        let mirror = Mirror::from_update(&update(vec![(1, root), (2, slider), (3, button)], 2));
        let s = mirror.get(NodeId(2)).unwrap();
        assert_eq!(s.attribute("role"), Some("slider"));
        assert_eq!(s.attribute("aria-label"), Some("shoulder_pan"));
        assert_eq!(s.attribute("aria-valuenow"), Some("0.3"));
        assert_eq!(s.attribute("aria-valuemin"), Some("-3"));
        assert_eq!(s.attribute("aria-valuetext"), Some("shoulder_pan 0.30 rad"));
        assert!(s.focusable);
        assert_eq!(s.control, Control::Slider { now: 0.3, min: -3.0, max: 3.0, step: None });
        let b = mirror.get(NodeId(3)).unwrap();
        assert_eq!(b.attribute("role"), Some("button"));
        assert_eq!(b.attribute("aria-disabled"), Some("true"));
        assert!(!b.focusable, "a disabled button is not a Tab stop");
        assert_eq!(mirror.elements.iter().map(|e| e.id.0).collect::<Vec<_>>(), vec![1, 2, 3]);
        assert_eq!(mirror.parents, vec![None, Some(0), Some(0)]);
        assert_eq!(mirror.focus, Some(NodeId(2)));
    }

    #[test]
    fn text_from_a_lesson_stays_text_and_labels_name_their_fields() {
        let mut root = Node::new(Role::Window);
        root.set_children(vec![NodeId(2), NodeId(3)]);
        let mut label = Node::new(Role::Label);
        label.set_value("<img src=x onerror=alert(1)>");
        let mut field = Node::new(Role::TextInput);
        field.push_labelled_by(NodeId(2));
        field.set_value("pi/2");
        field.set_children(vec![NodeId(4)]);
        let run = Node::new(Role::TextRun);
        let mirror = Mirror::from_update(&update(vec![(1, root), (2, label), (3, field), (4, run)], 1));
        let l = mirror.get(NodeId(2)).unwrap();
        assert_eq!(l.text.as_deref(), Some("<img src=x onerror=alert(1)>"));
        assert_eq!(l.tag, "div");
        let f = mirror.get(NodeId(3)).unwrap();
        assert_eq!((f.tag, f.value.as_deref()), ("input", Some("pi/2")));
        assert_eq!(f.attribute("aria-label"), Some("<img src=x onerror=alert(1)>"));
        assert!(f.children.is_empty(), "text runs are not mirrored");
        assert!(mirror.get(NodeId(4)).is_none());
    }

    #[test]
    fn slider_keys_step_and_stop_at_the_limits() {
        assert_eq!(slider_key("ArrowRight", false, 0.0, -1.0, 1.0, None), Some(0.02));
        assert_eq!(slider_key("ArrowLeft", true, 0.0, -1.0, 1.0, None), Some(-0.002));
        assert_eq!(slider_key("PageUp", false, 0.0, -1.0, 1.0, Some(0.05)), Some(0.5));
        assert_eq!(slider_key("PageUp", false, 0.9, -1.0, 1.0, Some(0.05)), Some(1.0));
        assert_eq!(slider_key("Home", false, 0.3, -1.0, 1.0, None), Some(-1.0));
        assert_eq!(slider_key("End", false, 0.3, -1.0, 1.0, None), Some(1.0));
        assert_eq!(slider_key("a", false, 0.3, -1.0, 1.0, None), None);
    }
}

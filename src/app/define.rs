//! *Define a robot*: a DH table editor and a screw-list editor (rows added, removed and
//! reordered; values typed as `0.4`, `pi/2`, `30deg`), a box to paste Lynch–Park's `Slist` (or
//! `Blist`) and `M`, and a download of the definition as the JSON file `--robot FILE.json`
//! reads. The robot is rebuilt live while the table is valid (camera and joint values kept);
//! while it is not, the robot stays and the first problem is shown. The format and the checks
//! are [`crate::robots::definition`]'s; this is only its editor.

use std::f64::consts::PI;

use eframe::egui;
use nalgebra::Matrix4;

use super::JaclabApp;
use super::export::{ExportFile, file_stem};
use super::robot_source::RobotSource;
use crate::kinematics::JointKind;
use crate::robots::definition::{DhDefinition, DhJointDef, PoeDefinition, RobotDefinition, ScrewFrame, TwistOrder};
use crate::robots::dh::DhConvention;
use crate::robots::lynch_park::parse_pasted;

/// Which table is edited.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DefineKind {
    /// A DH table.
    Dh,
    /// A screw list.
    Screws,
}

/// One DH row as typed: `a`, `α`, the fixed `d` (revolute) or `θ` (prismatic), the offset, and
/// optional limits.
#[derive(Debug, Clone, PartialEq)]
pub struct DhText {
    /// The joint's own name, if the definition gave one (default `q1`, `q2`, …).
    pub name: Option<String>,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// `a, α, d|θ, offset`.
    pub cells: [String; 4],
    /// Lower limit (empty: none).
    pub lo: String,
    /// Upper limit (empty: none).
    pub hi: String,
}

/// One screw as typed (six numbers in the chosen order) with optional limits.
#[derive(Debug, Clone, PartialEq)]
pub struct ScrewText {
    /// The joint's own name, if the definition gave one.
    pub name: Option<String>,
    /// The six numbers.
    pub cells: [String; 6],
    /// Lower limit (empty: none).
    pub lo: String,
    /// Upper limit (empty: none).
    pub hi: String,
}

/// The editor's state.
#[derive(Debug, Clone, PartialEq)]
pub struct DefineEditor {
    /// The window is open.
    pub open: bool,
    /// DH table or screw list.
    pub kind: DefineKind,
    /// The robot's name.
    pub name: String,
    /// DH convention.
    pub convention: DhConvention,
    /// DH rows.
    pub dh: Vec<DhText>,
    /// The DH table's `base` and `tool` transforms (kept from a loaded definition; not edited
    /// here).
    pub dh_base_tool: (Option<Matrix4<f64>>, Option<Matrix4<f64>>),
    /// Frame of the screws.
    pub frame: ScrewFrame,
    /// Order of each screw's numbers.
    pub order: TwistOrder,
    /// The home pose `M`: its top three rows (the last is `0 0 0 1`).
    pub home: [[String; 4]; 3],
    /// The screws.
    pub screws: Vec<ScrewText>,
    /// The paste box.
    pub paste: String,
    /// Why the table does not define a robot now, if it does not.
    pub problem: Option<String>,
}

fn cells<const N: usize>(values: [&str; N]) -> [String; N] {
    values.map(str::to_owned)
}

impl Default for DefineEditor {
    /// Starts with Spong's elbow arm (three revolute rows) and Lynch–Park's UR5 (Example 4.5).
    fn default() -> Self {
        let dh = |a: &str, alpha: &str, d: &str| DhText {
            name: None,
            kind: JointKind::Revolute,
            cells: cells([a, alpha, d, "0"]),
            lo: String::new(),
            hi: String::new(),
        };
        let screw = |s: [&str; 6]| ScrewText { name: None, cells: cells(s), lo: String::new(), hi: String::new() };
        Self {
            open: false,
            kind: DefineKind::Dh,
            name: "my_arm".to_owned(),
            convention: DhConvention::Standard,
            dh: vec![dh("0", "pi/2", "0.4"), dh("0.5", "0", "0"), dh("0.5", "0", "0")],
            dh_base_tool: (None, None),
            frame: ScrewFrame::Space,
            order: TwistOrder::Wv,
            home: [cells(["-1", "0", "0", "0.817"]), cells(["0", "0", "1", "0.191"]), cells(["0", "1", "0", "-0.006"])],
            screws: vec![
                screw(["0", "0", "1", "0", "0", "0"]),
                screw(["0", "1", "0", "-0.089", "0", "0"]),
                screw(["0", "1", "0", "-0.089", "0", "0.425"]),
                screw(["0", "1", "0", "-0.089", "0", "0.817"]),
                screw(["0", "0", "-1", "-0.109", "0.817", "0"]),
                screw(["0", "1", "0", "0.006", "0", "0.817"]),
            ],
            paste: String::new(),
            problem: None,
        }
    }
}

/// A number as the editor shows it: a simple multiple of π as `k*pi/d` (which reads back to
/// the same bits), otherwise the shortest form that reads back exactly.
pub fn pretty_number(x: f64) -> String {
    for d in 1..=12u32 {
        for k in -24..=24i32 {
            if k != 0 && (f64::from(k) * PI) / f64::from(d) == x {
                let factor = match k {
                    1 => String::new(),
                    -1 => "-".to_owned(),
                    k => format!("{k}*"),
                };
                return if d == 1 { format!("{factor}pi") } else { format!("{factor}pi/{d}") };
            }
        }
    }
    format!("{x}")
}

fn read(text: &str, what: &str) -> Result<f64, String> {
    let x =
        crate::units::parse_number("value", text).map_err(|_| format!("{what}: cannot read '{text}' as a number"))?;
    if x.is_finite() { Ok(x) } else { Err(format!("{what}: not a finite number")) }
}

fn limits(lo: &str, hi: &str, what: &str) -> Result<Option<(f64, f64)>, String> {
    match (lo.trim().is_empty(), hi.trim().is_empty()) {
        (true, true) => Ok(None),
        (false, false) => {
            let (lo, hi) = (read(lo, &format!("{what} lower limit"))?, read(hi, &format!("{what} upper limit"))?);
            if lo < hi { Ok(Some((lo, hi))) } else { Err(format!("{what}: lower limit {lo} must be below upper {hi}")) }
        }
        _ => Err(format!("{what}: give both limits or neither")),
    }
}

impl DefineEditor {
    /// The definition the tables describe, or the first problem (row and column named).
    pub fn definition(&self) -> Result<RobotDefinition, String> {
        let name = if self.name.trim().is_empty() { "my_arm".to_owned() } else { self.name.trim().to_owned() };
        let definition = match self.kind {
            DefineKind::Dh => {
                let mut joints = Vec::with_capacity(self.dh.len());
                for (i, row) in self.dh.iter().enumerate() {
                    let what = |column: &str| format!("row {}, {column}", i + 1);
                    let fixed = if row.kind == JointKind::Revolute { "d" } else { "θ" };
                    joints.push(DhJointDef {
                        name: row.name.clone(),
                        kind: row.kind,
                        a: read(&row.cells[0], &what("a"))?,
                        alpha: read(&row.cells[1], &what("α"))?,
                        fixed: read(&row.cells[2], &what(fixed))?,
                        offset: read(&row.cells[3], &what("offset"))?,
                        limits: limits(&row.lo, &row.hi, &format!("row {}", i + 1))?,
                    });
                }
                let (base, tool) = self.dh_base_tool;
                RobotDefinition::Dh(DhDefinition { name, convention: self.convention, joints, base, tool })
            }
            DefineKind::Screws => {
                let mut home = Matrix4::identity();
                for (r, row) in self.home.iter().enumerate() {
                    for (c, cell) in row.iter().enumerate() {
                        home[(r, c)] = read(cell, &format!("M row {}, column {}", r + 1, c + 1))?;
                    }
                }
                let mut screws = Vec::with_capacity(self.screws.len());
                let mut all_limits = Vec::new();
                for (i, s) in self.screws.iter().enumerate() {
                    let mut screw = [0.0; 6];
                    for (k, cell) in s.cells.iter().enumerate() {
                        screw[k] = read(cell, &format!("screw {}, number {}", i + 1, k + 1))?;
                    }
                    screws.push(screw);
                    all_limits.push(limits(&s.lo, &s.hi, &format!("screw {}", i + 1))?);
                }
                let limits = match all_limits.iter().all(Option::is_some) {
                    true => Some(all_limits.into_iter().flatten().collect()),
                    false if all_limits.iter().all(Option::is_none) => None,
                    false => return Err("give limits for every screw or for none".to_owned()),
                };
                let names: Vec<String> = self.screws.iter().filter_map(|s| s.name.clone()).collect();
                RobotDefinition::Poe(PoeDefinition {
                    name,
                    home,
                    frame: self.frame,
                    order: self.order,
                    screws,
                    limits,
                    joint_names: (names.len() == self.screws.len()).then_some(names),
                })
            }
        };
        definition.chain().map_err(|e| e.to_string())?;
        Ok(definition)
    }

    /// Fills the tables from `definition` (the robot shown, or a pasted one).
    pub fn load(&mut self, definition: &RobotDefinition) {
        let limits_text = |l: Option<(f64, f64)>| {
            l.map_or((String::new(), String::new()), |(lo, hi)| (pretty_number(lo), pretty_number(hi)))
        };
        match definition {
            RobotDefinition::Dh(d) => {
                self.kind = DefineKind::Dh;
                self.name = d.name.clone();
                self.convention = d.convention;
                self.dh_base_tool = (d.base, d.tool);
                self.dh = d
                    .joints
                    .iter()
                    .map(|j| {
                        let (lo, hi) = limits_text(j.limits);
                        let values = [j.a, j.alpha, j.fixed, j.offset].map(pretty_number);
                        DhText { name: j.name.clone(), kind: j.kind, cells: values, lo, hi }
                    })
                    .collect();
            }
            RobotDefinition::Poe(p) => {
                self.kind = DefineKind::Screws;
                self.name = p.name.clone();
                self.frame = p.frame;
                self.order = p.order;
                self.home = std::array::from_fn(|r| std::array::from_fn(|c| pretty_number(p.home[(r, c)])));
                self.screws = p
                    .screws
                    .iter()
                    .enumerate()
                    .map(|(i, s)| {
                        let (lo, hi) = limits_text(p.limits.as_ref().map(|l| l[i]));
                        let name = p.joint_names.as_ref().map(|n| n[i].clone());
                        ScrewText { name, cells: s.map(pretty_number), lo, hi }
                    })
                    .collect();
            }
        }
    }

    /// Reads the paste box (Lynch–Park's `Slist`/`Blist` and `M`) into the screw list.
    pub fn read_paste(&mut self) -> Result<(), String> {
        let name = if self.name.trim().is_empty() { "pasted" } else { self.name.trim() };
        let pasted = parse_pasted(&self.paste, name).map_err(|e| e.to_string())?;
        self.load(&RobotDefinition::Poe(pasted));
        Ok(())
    }
}

/// Buttons that move, add or remove rows.
enum RowEdit {
    Up(usize),
    Down(usize),
    Remove(usize),
}

/// A table cell, named for screen readers and tests (`q2 α`).
fn cell(ui: &mut egui::Ui, text: &mut String, width: f32, name: &str) -> bool {
    ui.add(egui::TextEdit::singleline(text).desired_width(width)).accessible_name(name).changed()
}

fn row_buttons(ui: &mut egui::Ui, i: usize, count: usize, edit: &mut Option<RowEdit>) {
    // ▲ and ▼ are in the monospace font only; × is in both.
    let up = egui::Button::new(egui::RichText::new("▲").monospace()).small();
    if ui.add_enabled(i > 0, up).on_hover_text("move up").clicked() {
        *edit = Some(RowEdit::Up(i));
    }
    let down = egui::Button::new(egui::RichText::new("▼").monospace()).small();
    if ui.add_enabled(i + 1 < count, down).on_hover_text("move down").clicked() {
        *edit = Some(RowEdit::Down(i));
    }
    if super::access::name(
        ui.add_enabled(count > 1, egui::Button::new("×").small()).on_hover_text("remove"),
        "remove this row",
    )
    .clicked()
    {
        *edit = Some(RowEdit::Remove(i));
    }
}

fn apply_edit<T>(rows: &mut Vec<T>, edit: Option<RowEdit>) -> bool {
    match edit {
        Some(RowEdit::Up(i)) => rows.swap(i, i - 1),
        Some(RowEdit::Down(i)) => rows.swap(i, i + 1),
        Some(RowEdit::Remove(i)) => {
            rows.remove(i);
        }
        None => return false,
    }
    true
}

impl JaclabApp {
    /// The *define a robot* window (opened from the robot panel).
    pub(super) fn define_window(&mut self, ctx: &egui::Context) {
        if !self.define.open {
            return;
        }
        let mut open = true;
        let mut changed = false;
        let mut download = false;
        let screen = ctx.content_rect();
        egui::Window::new("Define a robot")
            // Moved by dragging anywhere, with no collapse: egui's title-bar widget for either is
            // a button without a name for a screen reader (axe-core's aria-command-name).
            .collapsible(false)
            .drag_area(egui::WindowDrag::Anywhere)
            .open(&mut open)
            .default_width(560.0_f32.min(screen.width() - 16.0))
            .max_width(screen.width() - 16.0)
            .max_height(screen.height() - 16.0)
            .scroll([true, true])
            .show(ctx, |ui| {
                let editor = &mut self.define;
                ui.horizontal(|ui| {
                    changed |= ui.radio_value(&mut editor.kind, DefineKind::Dh, "DH table").changed();
                    changed |= ui.radio_value(&mut editor.kind, DefineKind::Screws, "screw list (PoE)").changed();
                    ui.label("name");
                    changed |= cell(ui, &mut editor.name, 120.0, "robot name");
                });
                ui.label(egui::RichText::new("Values in metres and radians; pi/2, 30deg and 2*pi/3 work.").small());
                egui::ScrollArea::both().max_height(320.0).show(ui, |ui| match editor.kind {
                    DefineKind::Dh => changed |= dh_table(ui, editor),
                    DefineKind::Screws => changed |= screw_table(ui, editor),
                });
                if editor.kind == DefineKind::Screws {
                    ui.collapsing("paste Slist and M (Lynch–Park's Python or MATLAB)", |ui| {
                        ui.add(
                            egui::TextEdit::multiline(&mut editor.paste)
                                .hint_text("M = np.array([[...], ...])\nSlist = np.array([[...], ...]).T")
                                .desired_rows(5)
                                .code_editor(),
                        )
                        .accessible_name("pasted Slist and M");
                        if ui.button("read Slist and M").clicked() {
                            match editor.read_paste() {
                                Ok(()) => changed = true,
                                Err(e) => editor.problem = Some(e),
                            }
                        }
                    });
                }
                match &editor.problem {
                    Some(problem) => {
                        ui.colored_label(ui.visuals().warn_fg_color, format!("not shown yet: {problem}"));
                    }
                    None => {
                        ui.label(egui::RichText::new("shown live; copy link carries it").small());
                    }
                }
                ui.horizontal(|ui| {
                    download = ui.button("download JSON").on_hover_text("the file --robot FILE.json reads").clicked();
                });
            });
        self.define.open = open;
        if changed {
            self.apply_definition();
        }
        if download {
            match self.define.definition() {
                Ok(definition) => {
                    let name = format!("{}.json", file_stem(definition.name()).replace('-', "_"));
                    let file = ExportFile { name, mime: "application/json", bytes: definition.to_json().into_bytes() };
                    self.deliver(file);
                }
                Err(e) => self.define.problem = Some(e),
            }
        }
    }

    /// Shows the editor's robot when its tables define one (in place while a defined robot is
    /// shown), or records why not.
    pub fn apply_definition(&mut self) {
        match self.define.definition() {
            Ok(definition) => {
                self.define.problem = None;
                if self.state.definition.as_ref() != Some(&definition) {
                    let in_place = matches!(self.source, RobotSource::Defined(_));
                    if let Err(e) = self.show_definition(definition, in_place) {
                        self.define.problem = Some(e);
                    }
                }
            }
            Err(e) => self.define.problem = Some(e),
        }
    }
}

fn dh_table(ui: &mut egui::Ui, editor: &mut DefineEditor) -> bool {
    let mut changed = false;
    ui.horizontal(|ui| {
        changed |= ui.radio_value(&mut editor.convention, DhConvention::Standard, "standard (Spong, Corke)").changed();
        changed |= ui.radio_value(&mut editor.convention, DhConvention::Modified, "modified (Craig)").changed();
    });
    let mut edit = None;
    let count = editor.dh.len();
    egui::Grid::new("dh_table").striped(true).show(ui, |ui| {
        for title in ["joint", "type", "a", "α", "d / θ", "offset", "lower", "upper", ""] {
            ui.strong(title);
        }
        ui.end_row();
        for (i, row) in editor.dh.iter_mut().enumerate() {
            ui.label(row.name.clone().unwrap_or_else(|| format!("q{}", i + 1)));
            let label = if row.kind == JointKind::Revolute { "R" } else { "P" };
            if ui.button(label).on_hover_text("revolute (θ = q + offset) or prismatic (d = q + offset)").clicked() {
                row.kind = if row.kind == JointKind::Revolute { JointKind::Prismatic } else { JointKind::Revolute };
                changed = true;
            }
            for (c, column) in row.cells.iter_mut().zip(["a", "α", "d / θ", "offset"]) {
                changed |= cell(ui, c, 70.0, &format!("q{} {column}", i + 1));
            }
            changed |= cell(ui, &mut row.lo, 55.0, &format!("q{} lower", i + 1));
            changed |= cell(ui, &mut row.hi, 55.0, &format!("q{} upper", i + 1));
            ui.horizontal(|ui| row_buttons(ui, i, count, &mut edit));
            ui.end_row();
        }
    });
    changed |= apply_edit(&mut editor.dh, edit);
    if ui.button("add joint").clicked() {
        let last = editor.dh.last().cloned();
        editor.dh.push(last.map(|l| DhText { name: None, ..l }).unwrap_or(DhText {
            name: None,
            kind: JointKind::Revolute,
            cells: cells(["0.3", "0", "0", "0"]),
            lo: String::new(),
            hi: String::new(),
        }));
        changed = true;
    }
    ui.label(egui::RichText::new("d / θ: the fixed one (d of a revolute joint, θ of a prismatic one)").small());
    if editor.dh_base_tool != (None, None) {
        ui.label(egui::RichText::new("the file's base and tool transforms are kept").small());
    }
    changed
}

fn screw_table(ui: &mut egui::Ui, editor: &mut DefineEditor) -> bool {
    let mut changed = false;
    ui.horizontal(|ui| {
        changed |= ui.radio_value(&mut editor.frame, ScrewFrame::Space, "space frame (S list)").changed();
        changed |= ui.radio_value(&mut editor.frame, ScrewFrame::Body, "body frame (B list)").changed();
        ui.separator();
        changed |= ui.radio_value(&mut editor.order, TwistOrder::Wv, "[ω; v] (Lynch–Park)").changed();
        changed |= ui.radio_value(&mut editor.order, TwistOrder::Vw, "[v; ω]").changed();
    });
    ui.label("home pose M = g_st(0)");
    egui::Grid::new("home").show(ui, |ui| {
        for (r, row) in editor.home.iter_mut().enumerate() {
            for (c, value) in row.iter_mut().enumerate() {
                changed |= cell(ui, value, 70.0, &format!("M row {} column {}", r + 1, c + 1));
            }
            ui.end_row();
        }
        for x in ["0", "0", "0", "1"] {
            ui.label(x);
        }
        ui.end_row();
    });
    let names = match editor.order {
        TwistOrder::Wv => ["ωx", "ωy", "ωz", "vx", "vy", "vz"],
        TwistOrder::Vw => ["vx", "vy", "vz", "ωx", "ωy", "ωz"],
    };
    let mut edit = None;
    let count = editor.screws.len();
    egui::Grid::new("screws").striped(true).show(ui, |ui| {
        ui.strong("joint");
        for n in names {
            ui.strong(n);
        }
        for title in ["lower", "upper", ""] {
            ui.strong(title);
        }
        ui.end_row();
        for (i, screw) in editor.screws.iter_mut().enumerate() {
            ui.label(screw.name.clone().unwrap_or_else(|| format!("q{}", i + 1)));
            for (c, column) in screw.cells.iter_mut().zip(names) {
                changed |= cell(ui, c, 52.0, &format!("q{} {column}", i + 1));
            }
            changed |= cell(ui, &mut screw.lo, 48.0, &format!("q{} lower", i + 1));
            changed |= cell(ui, &mut screw.hi, 48.0, &format!("q{} upper", i + 1));
            ui.horizontal(|ui| row_buttons(ui, i, count, &mut edit));
            ui.end_row();
        }
    });
    changed |= apply_edit(&mut editor.screws, edit);
    if ui.button("add screw").clicked() {
        editor.screws.push(ScrewText {
            name: None,
            cells: cells(["0", "0", "1", "0", "0", "0"]),
            lo: String::new(),
            hi: String::new(),
        });
        changed = true;
    }
    changed
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_editor_defines_the_robot_its_tables_say() {
        let mut app = JaclabApp::headless().unwrap();
        app.apply_definition();
        assert_eq!(app.state().robot, "defined:my_arm");
        assert_eq!(app.robot.chain.dof_count(), 3);
        // Spong's elbow arm: the same chain as typed by hand.
        let spong = crate::robots::dh::DhTable::new(
            DhConvention::Standard,
            vec![
                crate::robots::dh::DhRow::revolute("q1", 0.0, std::f64::consts::FRAC_PI_2, 0.4, None),
                crate::robots::dh::DhRow::revolute("q2", 0.5, 0.0, 0.0, None),
                crate::robots::dh::DhRow::revolute("q3", 0.5, 0.0, 0.0, None),
            ],
        )
        .to_chain("spong")
        .unwrap();
        app.state.q = vec![0.3, -0.2, 0.9];
        assert_eq!(app.robot.chain.base_from_tool(&app.state.q).unwrap(), spong.base_from_tool(&app.state.q).unwrap());
        // Editing live keeps the pose; a bad cell keeps the robot and names the cell.
        app.define.dh.push(DhText {
            name: None,
            kind: JointKind::Prismatic,
            cells: cells(["0", "0", "0", "0.1"]),
            lo: "0".into(),
            hi: "0.5".into(),
        });
        app.apply_definition();
        assert_eq!(app.robot.chain.dof_count(), 4);
        assert_eq!(&app.state.q[..3], [0.3, -0.2, 0.9]);
        app.define.dh[1].cells[1] = "ninety".into();
        app.apply_definition();
        assert_eq!(app.robot.chain.dof_count(), 4);
        assert_eq!(app.define.problem.as_deref(), Some("row 2, α: cannot read 'ninety' as a number"));
        // Limits typed the wrong way round (half-typed: "1" of "10") are a problem, not a panic.
        app.define.dh[1].cells[1] = "0".into();
        app.define.dh[3].hi = "-1".into();
        app.apply_definition();
        assert_eq!(app.define.problem.as_deref(), Some("row 4: lower limit 0 must be below upper -1"));
        app.define.dh[3].hi = "0.5".into();
        // A defined robot opened from a link or file is what the editor starts from.
        let linked = RobotDefinition::from_compact(
            "dh;modified;exercise;r~shoulder,0,0,0.3,0;p,0.2,pi/2,0,0.1,0,0.4;tool,1,0,0,0,0,1,0,0,0,0,1,0.05,0,0,0,1",
        )
        .unwrap();
        app.show_definition(linked.clone(), false).unwrap();
        app.define.load(&linked);
        assert_eq!(app.define.definition().unwrap(), linked, "names and the tool survive the editor");
        // The screw list, filled from pasted Lynch–Park code.
        app.define.kind = DefineKind::Screws;
        app.define.paste = "M = np.array([[1,0,0,0],[0,1,0,1.2],[0,0,1,0],[0,0,0,1]])\nSlist = np.array([[0,0,1,0,0,0],[0,0,1,0.6,0,0]]).T".into();
        app.define.read_paste().unwrap();
        app.apply_definition();
        assert_eq!(app.define.problem, None);
        assert_eq!(app.robot.chain.dof_count(), 2);
        let planar = crate::robots::builtin::planar2r(0.6, 0.6).unwrap();
        let q = [0.4, -0.7];
        let p = app.robot.chain.base_from_tool(&q).unwrap().translation.vector;
        // Lynch–Park's arm points along +y at home; Spong's along +x: a quarter turn apart.
        let s = planar.base_from_tool(&[q[0] + std::f64::consts::FRAC_PI_2, q[1]]).unwrap().translation.vector;
        assert!((p - s).norm() < 1e-12, "{p} vs {s}");
    }

    #[test]
    fn numbers_show_as_people_write_them_and_read_back_exactly() {
        for x in [PI / 2.0, -PI / 2.0, 2.0 * PI / 3.0, PI, -PI, 0.4, 1e-3, -0.39225, 0.0] {
            let text = pretty_number(x);
            assert_eq!(crate::units::parse_number("x", &text).unwrap(), x, "{text}");
        }
        assert_eq!(pretty_number(PI / 2.0), "pi/2");
        assert_eq!(pretty_number(-2.0 * PI / 3.0), "-2*pi/3");
        assert_eq!(pretty_number(0.4), "0.4");
    }
}

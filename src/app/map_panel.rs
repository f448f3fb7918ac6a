//! The manipulability map window: two joints, a measure, the map with the current pose as a
//! crosshair and the singular curves; click or drag on the map to move those two joints. The
//! map follows the other joints and the robot's parameters, computed a slice per frame (see
//! [`MapJob`]) so no frame freezes.

use eframe::egui;

use super::JaclabApp;
use crate::kinematics::Chain;
use crate::kinematics::dexterity::Measure;
use crate::kinematics::joint_map::{JointMap, MapJob, MapSpec};
use crate::render::colormap::ColourScale;
use crate::render::map_image::{cell_centre, value_at};

/// Cells computed per frame (a few milliseconds natively and in the browser).
const CELLS_PER_FRAME: usize = 12_288;
/// The map sizes offered.
pub const SIZES: [usize; 3] = [64, 128, 256];
/// The map's side on screen (points).
const SIDE: f32 = 256.0;

/// A clock in milliseconds (the page's `performance.now()` on the web).
pub(super) fn now_ms() -> f64 {
    #[cfg(target_arch = "wasm32")]
    return super::web::now_ms();
    #[cfg(not(target_arch = "wasm32"))]
    {
        use std::sync::OnceLock;
        static START: OnceLock<std::time::Instant> = OnceLock::new();
        START.get_or_init(std::time::Instant::now).elapsed().as_secs_f64() * 1000.0
    }
}

/// What the window shows and the map being computed.
pub struct MapView {
    /// The joint along x.
    pub x: usize,
    /// The joint along y.
    pub y: usize,
    /// The measure.
    pub measure: Measure,
    /// Samples per side.
    pub size: usize,
    /// The chain and the pose (other joints) the map is for.
    made_for: Option<(Chain, Vec<f64>, MapSpec)>,
    job: Option<MapJob>,
    map: Option<JointMap>,
    texture: Option<egui::TextureHandle>,
    /// The error of the last attempt.
    error: Option<String>,
    /// Milliseconds spent computing the map shown (the cells and the curves, not the frames
    /// between its slices).
    compute_ms: f64,
}

impl MapView {
    /// A map over the first two joints (the second and third for a six-joint arm: shoulder and
    /// elbow), manipulability, 128 per side.
    pub fn new(chain: &Chain) -> Self {
        let (x, y) = if chain.dof_count() >= 3 { (1, 2) } else { (0, 1.min(chain.dof_count() - 1)) };
        Self {
            x,
            y,
            measure: Measure::Manipulability,
            size: 128,
            made_for: None,
            job: None,
            map: None,
            texture: None,
            error: None,
            compute_ms: 0.0,
        }
    }

    /// Forgets the map so that the next frame computes it again (after its joints, measure or
    /// size were changed from outside the window).
    pub fn invalidate(&mut self) {
        self.made_for = None;
        self.map = None;
        self.job = None;
    }

    /// The fraction computed, 0 to 1.
    pub fn progress(&self) -> f64 {
        match (&self.job, &self.map) {
            (_, Some(_)) => 1.0,
            (Some(job), None) => job.progress(),
            (None, None) => 0.0,
        }
    }

    /// The finished map, if any.
    pub fn map(&self) -> Option<&JointMap> {
        self.map.as_ref()
    }

    /// The spec the map is computed for, its ranges resolved.
    pub fn spec(&self) -> Option<&MapSpec> {
        match (&self.map, &self.job) {
            (Some(map), _) => Some(&map.spec),
            (None, Some(job)) => Some(job.spec()),
            _ => None,
        }
    }

    /// Milliseconds spent computing the map so far.
    pub fn compute_ms(&self) -> f64 {
        self.compute_ms
    }

    /// The error that stopped the map, if any.
    pub fn error(&self) -> Option<&str> {
        self.error.as_deref()
    }

    /// Starts again when the chain, the other joints or the choices changed (unless `hold`:
    /// while an animation moves every joint, the map shown stays until it stops); then computes
    /// one more slice. Returns true while there is more to compute. Two equal joints compute
    /// nothing (the window asks for two different ones).
    pub fn update(&mut self, chain: &Chain, q: &[f64], rows: crate::kinematics::RowSet, hold: bool) -> bool {
        let n = chain.dof_count();
        if self.x >= n || self.y >= n {
            *self = Self::new(chain);
        }
        if self.x == self.y {
            return false;
        }
        let mut others = q.to_vec();
        others[self.x] = 0.0;
        others[self.y] = 0.0;
        let spec = MapSpec { rows, ..MapSpec::new(self.x, self.y, self.size, self.measure) };
        let same = self.made_for.as_ref().is_some_and(|(c, o, s)| c == chain && *o == others && *s == spec);
        let shown = self.map.is_some() || self.job.is_some();
        if !same && hold && shown && self.made_for.as_ref().is_some_and(|(c, _, s)| c == chain && *s == spec) {
            return false;
        }
        if !same {
            self.made_for = Some((chain.clone(), others, spec.clone()));
            self.map = None;
            self.error = None;
            self.compute_ms = 0.0;
            match MapJob::new(chain, q, &spec) {
                Ok(job) => self.job = Some(job),
                Err(e) => {
                    self.job = None;
                    self.error = Some(e.to_string());
                }
            }
            // A map not shown before (its window opens in this frame, with all its text and
            // controls, often beside a new robot) computes its first slice in the next frame:
            // one frame doing both was a task of 165 ms on a software renderer (explore.mjs).
            if !shown {
                return self.job.is_some();
            }
        }
        if self.job.is_none() {
            return false;
        }
        let lines = (CELLS_PER_FRAME / self.size).max(1);
        let started = now_ms();
        let more = self.advance_job(lines);
        self.compute_ms += now_ms() - started;
        more
    }

    /// One slice of the job, and the curves once the cells are done.
    fn advance_job(&mut self, lines: usize) -> bool {
        let Some(job) = &mut self.job else { return false };
        match job.advance(lines) {
            Ok(false) => true,
            Ok(true) => {
                if let Some(job) = self.job.take() {
                    match job.finish() {
                        Ok(map) => self.map = Some(map),
                        Err(e) => self.error = Some(e.to_string()),
                    }
                }
                false
            }
            Err(e) => {
                self.job = None;
                self.error = Some(e.to_string());
                false
            }
        }
    }

    /// The values so far and the axes.
    fn values(&self) -> Option<(&[f64], &[f64], &[f64])> {
        match (&self.map, &self.job) {
            (Some(m), _) => Some((&m.values, &m.xs, &m.ys)),
            (None, Some(job)) => {
                let (xs, ys) = job.axes();
                Some((job.values(), xs, ys))
            }
            _ => None,
        }
    }

    /// Forgets the picture's texture (it belonged to a renderer that is gone); the next frame
    /// makes it again.
    pub(super) fn forget_texture(&mut self) {
        self.texture = None;
    }

    /// The cells as an image, y up.
    fn image(&self) -> Option<egui::ColorImage> {
        let (values, xs, ys) = self.values()?;
        let scale = ColourScale::spanning(self.measure, values);
        let (w, h) = (xs.len(), ys.len());
        let mut pixels = Vec::with_capacity(w * h);
        for row in (0..h).rev() {
            for col in 0..w {
                let [r, g, b] = scale.colour(values[row * w + col]);
                pixels.push(egui::Color32::from_rgb(r, g, b));
            }
        }
        Some(egui::ColorImage::new([w, h], pixels))
    }
}

/// The map in words for a screen reader: the pose's cell and its value against the map's
/// range, and the singular curves.
fn map_description(view: &MapView, names: &[String], q: &[f64], scale: Option<&ColourScale>) -> String {
    let (qx, qy) = (q[view.x], q[view.y]);
    let mut text = format!("This pose: {} {qx:.2}, {} {qy:.2}", names[view.x], names[view.y]);
    if let Some((values, xs, ys)) = view.values()
        && let (Some(&x0), Some(&x1), Some(&y0), Some(&y1)) = (xs.first(), xs.last(), ys.first(), ys.last())
    {
        let cell = |v: f64, lo: f64, hi: f64, n: usize| {
            if n < 2 || hi == lo {
                0
            } else {
                (((v - lo) / (hi - lo)) * (n - 1) as f64).round().clamp(0.0, (n - 1) as f64) as usize
            }
        };
        let (col, row) = (cell(qx, x0, x1, xs.len()), cell(qy, y0, y1, ys.len()));
        if let Some(value) = values.get(row * xs.len() + col) {
            text.push_str(&format!(", {} {value:.3e}", view.measure.name()));
        }
        if let Some(scale) = scale {
            text.push_str(&format!(" (the map runs from {:.3e} to {:.3e})", scale.dark, scale.bright));
        }
    }
    match &view.map {
        Some(map) => {
            text.push_str(&format!(". {} singular curve(s): {}.", map.singular_curves.len(), map.curves.describe()))
        }
        None => text.push_str(&format!(". Computing: {:.0} %.", view.progress() * 100.0)),
    }
    text
}

impl JaclabApp {
    /// The map window (open while `self.map` is set).
    pub(super) fn map_window(&mut self, ctx: &egui::Context) {
        let rows = self.task_rows();
        let animating = self.snap.as_ref().is_some_and(|r| r.heading != 0.0 || r.preview)
            || self.self_motion.as_ref().is_some_and(|p| p.playing);
        let Some(view) = &mut self.map else { return };
        // (A pass egui lays out again computes nothing: its slice would be computed twice.)
        if !ctx.will_discard() && view.update(&self.robot.chain, &self.state.q, rows, animating) {
            ctx.request_repaint();
        }
        let names = self.robot.chain.dof_names();
        let mut open = true;
        let mut moved: Option<(f64, f64)> = None;
        // Over the view's top-left corner, away from the panels' controls.
        let corner = self.layout.last.view.left_top() + egui::vec2(8.0, 8.0);
        egui::Window::new("Manipulability map")
            // Moved by dragging anywhere, with no collapse: egui's title-bar widget for either is
            // a button without a name for a screen reader (axe-core's aria-command-name).
            .collapsible(false)
            .drag_area(egui::WindowDrag::Anywhere)
            .default_pos(corner)
            .open(&mut open)
            .resizable(false)
            .default_width(SIDE + 40.0)
            .show(ctx, |ui| {
                ui.horizontal_wrapped(|ui| {
                    for (label, axis) in [("x joint", &mut view.x), ("y joint", &mut view.y)] {
                        egui::ComboBox::new(("map-axis", label), label)
                            .selected_text(format!("q{} {}", *axis + 1, names[*axis]))
                            .show_ui(ui, |ui| {
                                for (i, name) in names.iter().enumerate() {
                                    ui.selectable_value(axis, i, format!("q{} {name}", i + 1));
                                }
                            });
                    }
                });
                ui.horizontal_wrapped(|ui| {
                    egui::ComboBox::new("map-measure", "measure").selected_text(view.measure.name()).show_ui(
                        ui,
                        |ui| {
                            for m in Measure::ALL {
                                ui.selectable_value(&mut view.measure, m, m.name());
                            }
                        },
                    );
                    egui::ComboBox::new("map-size", "size").selected_text(format!("{0}×{0}", view.size)).show_ui(
                        ui,
                        |ui| {
                            for s in SIZES {
                                ui.selectable_value(&mut view.size, s, format!("{s}×{s}"));
                            }
                        },
                    );
                });
                if view.x == view.y {
                    ui.colored_label(ui.visuals().warn_fg_color, "pick two different joints");
                    return;
                }
                if let Some(e) = &view.error {
                    ui.colored_label(ui.visuals().error_fg_color, e);
                    return;
                }
                ui.label(format!("{}, rows {} [{}]", view.measure.formula(), rows.name(), rows.labels().join(", ")));
                if let Some(image) = view.image() {
                    match &mut view.texture {
                        Some(t) => t.set(image, egui::TextureOptions::NEAREST),
                        None => {
                            view.texture =
                                Some(ctx.load_texture("manipulability-map", image, egui::TextureOptions::NEAREST))
                        }
                    }
                }
                let (rect, response) = ui.allocate_exact_size(egui::vec2(SIDE, SIDE), egui::Sense::click_and_drag());
                let Some(spec) = view.spec().cloned() else { return };
                let (Some((x0, x1)), Some((y0, y1))) = (spec.x_range, spec.y_range) else { return };
                let painter = ui.painter_at(rect);
                if let Some(texture) = &view.texture {
                    painter.image(
                        texture.id(),
                        rect,
                        egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0)),
                        egui::Color32::WHITE,
                    );
                }
                // Sample i sits at the centre of texture cell i, as in the PNG.
                let (w, h) = (spec.width, spec.height);
                let to_screen = |x: f64, y: f64| {
                    let fx = cell_centre(x, (x0, x1), w);
                    let fy = cell_centre(y, (y0, y1), h);
                    egui::pos2(rect.left() + fx as f32 * rect.width(), rect.bottom() - fy as f32 * rect.height())
                };
                if let Some(map) = &view.map {
                    for curve in &map.singular_curves {
                        let points: Vec<egui::Pos2> = curve.iter().map(|p| to_screen(p[0], p[1])).collect();
                        painter.add(egui::Shape::line(points, egui::Stroke::new(1.5, egui::Color32::WHITE)));
                    }
                }
                let here = to_screen(self.state.q[view.x], self.state.q[view.y]);
                // Dashed, with a ring at the pose: told from the solid curves without hue.
                let cross = egui::Stroke::new(1.5, egui::Color32::from_rgb(255, 80, 80));
                for line in [
                    [egui::pos2(rect.left(), here.y), egui::pos2(rect.right(), here.y)],
                    [egui::pos2(here.x, rect.top()), egui::pos2(here.x, rect.bottom())],
                ] {
                    painter.extend(egui::Shape::dashed_line(&line, cross, 6.0, 4.0));
                }
                painter.circle_stroke(here, 5.0, egui::Stroke::new(3.0, egui::Color32::BLACK));
                painter.circle_stroke(here, 5.0, egui::Stroke::new(1.5, egui::Color32::WHITE));
                if (response.clicked() || response.dragged())
                    && let Some(p) = response.interact_pointer_pos()
                {
                    let fx = f64::from((p.x - rect.left()) / rect.width());
                    let fy = f64::from((rect.bottom() - p.y) / rect.height());
                    moved = Some((value_at(fx, (x0, x1), w), value_at(fy, (y0, y1), h)));
                }
                // By keys once focused: ← → move the x joint a cell, ↑ ↓ the y joint.
                let (cell_x, cell_y) = ((x1 - x0) / (w.max(2) - 1) as f64, (y1 - y0) / (h.max(2) - 1) as f64);
                if response.has_focus() {
                    ui.memory_mut(|m| {
                        m.set_focus_lock_filter(
                            response.id,
                            egui::EventFilter { horizontal_arrows: true, vertical_arrows: true, ..Default::default() },
                        )
                    });
                    let step = ui.input(|i| {
                        let k = |key| f64::from(u8::from(i.key_pressed(key)));
                        (
                            k(egui::Key::ArrowRight) - k(egui::Key::ArrowLeft),
                            k(egui::Key::ArrowUp) - k(egui::Key::ArrowDown),
                        )
                    });
                    if step != (0.0, 0.0) {
                        let (qx, qy) = (self.state.q[view.x], self.state.q[view.y]);
                        moved = Some((
                            (qx + step.0 * cell_x).clamp(x0.min(x1), x0.max(x1)),
                            (qy + step.1 * cell_y).clamp(y0.min(y1), y0.max(y1)),
                        ));
                    }
                }
                let scale = view.values().map(|(v, _, _)| ColourScale::spanning(view.measure, v));
                // (Described only while the tree is built: the closure runs only then.)
                let q = &self.state.q;
                response.ctx.accesskit_node_builder(response.id, |node| {
                    node.set_role(egui::accesskit::Role::Application);
                    node.set_role_description("map");
                    node.set_label(format!(
                        "{} map over {} and {}: arrows move the two joints a cell",
                        view.measure.name(),
                        names[view.x],
                        names[view.y]
                    ));
                    node.set_description(map_description(view, &names, q, scale.as_ref()));
                });
                ui.horizontal(|ui| {
                    ui.label(format!(
                        "x {} {:.2}…{:.2}, y {} {:.2}…{:.2}",
                        names[view.x], x0, x1, names[view.y], y0, y1
                    ));
                });
                if let Some(scale) = scale {
                    ui.label(format!("dark {:.3e} → bright {:.3e} (viridis)", scale.dark, scale.bright));
                }
                ui.label("solid white lines: singular poses; dashed cross and ring: this pose");
                match &view.map {
                    Some(map) => {
                        ui.label(format!(
                            "{} singular curve(s) in white; {}",
                            map.singular_curves.len(),
                            map.curves.describe()
                        ));
                    }
                    None => {
                        ui.add(egui::ProgressBar::new(view.progress() as f32).desired_width(SIDE).show_percentage());
                    }
                }
                self.layout.current.map = Some(rect);
            });
        if let Some((x, y)) = moved
            && let Some(view) = &self.map
        {
            self.state.q[view.x] = x;
            self.state.q[view.y] = y;
        }
        if !open {
            self.map = None;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_view_computes_progressively_and_restarts_when_the_other_joints_move() {
        let Some(Ok(ur5)) = crate::robots::builtin::find("ur5").map(|r| r.chain(&[])) else { panic!() };
        let mut view = MapView::new(&ur5);
        assert_eq!((view.x, view.y), (1, 2));
        view.size = 128;
        let q = [0.3, -1.2, 1.4, -1.6, -1.4, 0.2];
        let rows = crate::kinematics::RowSet::All;
        // The frame that opens the map computes nothing yet.
        assert!(view.update(&ur5, &q, rows, false));
        assert_eq!(view.progress(), 0.0);
        let mut frames = 0;
        while view.update(&ur5, &q, rows, false) {
            frames += 1;
            assert!(view.progress() < 1.0);
        }
        assert!(frames >= 1, "a 128×128 map takes more than one frame's slice");
        assert_eq!(view.progress(), 1.0);
        // Moving the map's own joints keeps it; moving another restarts it.
        let mut moved = q;
        moved[1] = 0.5;
        moved[2] = -0.5;
        assert!(!view.update(&ur5, &moved, rows, false));
        assert!(view.map().is_some());
        moved[4] = 0.0;
        // While an animation holds it, the map shown stays; then it starts again.
        assert!(!view.update(&ur5, &moved, rows, true));
        assert!(view.map().is_some());
        view.update(&ur5, &moved, rows, false);
        assert!(view.map().is_none() || view.progress() == 1.0);
        assert!(view.image().is_some());
    }
}

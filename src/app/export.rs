//! Keep and share: the link to what is shown, the view as PNG, the Jacobian and the analysis
//! as JSON, CSV and LaTeX (the same text as `jaclab jacobian` / `jaclab analyze` print).
//!
//! On the web a file is offered as a download; natively it is written into a folder the user
//! names (the working directory by default) and the path is shown.

use eframe::egui;

use super::JaclabApp;
use crate::report::{AnalysisReport, JacobianReport};

/// One exported file: its name, MIME type and contents.
#[derive(Debug, Clone, PartialEq)]
pub struct ExportFile {
    /// Suggested file name (`jaclab-puma560-geometric.json`).
    pub name: String,
    /// MIME type.
    pub mime: &'static str,
    /// The bytes.
    pub bytes: Vec<u8>,
}

/// What can be exported as text.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TextExport {
    /// The Jacobian as JSON (`jaclab jacobian --format json`).
    JacobianJson,
    /// The Jacobian as CSV.
    JacobianCsv,
    /// The Jacobian as a LaTeX `bmatrix`.
    JacobianLatex,
    /// The singularity analysis as JSON (`jaclab analyze --format json`).
    AnalysisJson,
}

impl TextExport {
    /// Every text export, in button order.
    pub const ALL: [TextExport; 4] =
        [TextExport::JacobianJson, TextExport::JacobianCsv, TextExport::JacobianLatex, TextExport::AnalysisJson];

    /// The name in `window.jaclab.export(name)`: `json`, `csv`, `latex`, `analysis`.
    pub fn name(self) -> &'static str {
        match self {
            TextExport::JacobianJson => "json",
            TextExport::JacobianCsv => "csv",
            TextExport::JacobianLatex => "latex",
            TextExport::AnalysisJson => "analysis",
        }
    }

    /// The export called `name` ([`TextExport::name`]).
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|e| e.name() == name)
    }

    /// The button label.
    pub fn label(self) -> &'static str {
        match self {
            TextExport::JacobianJson => "Jacobian JSON",
            TextExport::JacobianCsv => "Jacobian CSV",
            TextExport::JacobianLatex => "Jacobian LaTeX",
            TextExport::AnalysisJson => "analysis JSON",
        }
    }

    /// The copy button's label (beside "copy:").
    pub fn short_label(self) -> &'static str {
        match self {
            TextExport::JacobianJson => "JSON",
            TextExport::JacobianCsv => "CSV",
            TextExport::JacobianLatex => "LaTeX",
            TextExport::AnalysisJson => "analysis",
        }
    }
}

/// Keeps file names to letters, digits, `-` and `_` (anything else becomes `_`).
pub(super) fn file_stem(text: &str) -> String {
    let stem: String =
        text.chars().map(|c| if c.is_ascii_alphanumeric() || c == '-' || c == '_' { c } else { '_' }).collect();
    stem.trim_matches('_').to_owned()
}

impl JaclabApp {
    /// The robot's short name for file names (a URDF's robot name, not its path).
    fn export_stem(&self) -> String {
        let stem = file_stem(self.robot.chain.name());
        if stem.is_empty() { "robot".to_owned() } else { stem }
    }

    /// The text of an export for what is shown, or why there is none (a representation
    /// singularity has no analytical Jacobian, for example).
    pub fn export_text(&self, what: TextExport) -> Result<ExportFile, String> {
        let chain = &self.robot.chain;
        let q = &self.state.q;
        let stem = self.export_stem();
        if what == TextExport::AnalysisJson {
            let analysis = self.analysis().map_err(|e| e.to_string())?;
            let text = AnalysisReport { chain, q, analysis: &analysis }.json();
            return Ok(ExportFile {
                name: format!("jaclab-{stem}-analysis.json"),
                mime: "application/json",
                bytes: text.into_bytes(),
            });
        }
        let jacobian = self.jacobian().map_err(|e| e.to_string())?;
        let base_from_tool = chain.base_from_tool(q).map_err(|e| e.to_string())?;
        let report = JacobianReport {
            chain,
            q,
            kind: self.state.kind,
            reference: self.reference(),
            jacobian: &jacobian,
            base_from_tool,
            row_order: self.state.row_order,
        };
        let kind = self.state.kind.name();
        let (text, extension, mime) = match what {
            TextExport::JacobianCsv => (report.csv(), "csv", "text/csv"),
            TextExport::JacobianLatex => (report.latex(), "tex", "application/x-tex"),
            _ => (report.json(), "json", "application/json"),
        };
        Ok(ExportFile { name: format!("jaclab-{stem}-{kind}.{extension}"), mime, bytes: text.into_bytes() })
    }

    /// The shareable link: on the web the page's address with the state in its fragment,
    /// natively the fragment alone (`#robot=…`), which the web app and `apply_hash` take.
    pub fn share_link(&self) -> String {
        let fragment = format!("#{}", self.hash());
        #[cfg(target_arch = "wasm32")]
        {
            super::web::page_address() + &fragment
        }
        #[cfg(not(target_arch = "wasm32"))]
        {
            fragment
        }
    }

    /// Exports `what` (`png` or a [`TextExport::name`]) as the buttons do: a PNG is taken from
    /// the next frame drawn, text is delivered at once.
    pub fn request_export(&mut self, what: &str) -> Result<(), String> {
        if what == "png" {
            let viewport = self.viewport.as_mut().ok_or("there is no 3-D view to export")?;
            viewport.request_png();
            if let Some(ctx) = &self.ctx {
                ctx.request_repaint();
            }
            return Ok(());
        }
        let kind = TextExport::from_name(what)
            .ok_or_else(|| format!("unknown export '{what}' (png, json, csv, latex, analysis)"))?;
        let file = self.export_text(kind)?;
        self.deliver(file);
        Ok(())
    }

    /// Hands a file to the user: a download on the web, a file in the export folder natively.
    pub(super) fn deliver(&mut self, file: ExportFile) {
        #[cfg(target_arch = "wasm32")]
        {
            match super::web::download(&file.name, file.mime, &file.bytes) {
                Ok(()) => self.notice = Some(format!("downloaded {}", file.name)),
                Err(e) => self.error = Some(format!("could not download {}: {e}", file.name)),
            }
        }
        #[cfg(not(target_arch = "wasm32"))]
        {
            let path = std::path::Path::new(self.export_dir.trim()).join(&file.name);
            match std::fs::write(&path, &file.bytes) {
                Ok(()) => {
                    let shown = std::fs::canonicalize(&path).unwrap_or(path);
                    self.notice = Some(format!("saved {}", shown.display()));
                }
                Err(e) => self.error = Some(format!("could not save {}: {e}", path.display())),
            }
        }
    }

    /// Called each frame: delivers the PNG once the GPU has copied the view back.
    pub(super) fn poll_png(&mut self, frame: &eframe::Frame) {
        let Some(viewport) = self.viewport.as_mut() else { return };
        match viewport.poll_png(frame) {
            None => {}
            Some(Ok(png)) => {
                let name = format!("jaclab-{}.png", self.export_stem());
                self.deliver(ExportFile { name, mime: "image/png", bytes: png });
            }
            Some(Err(e)) => self.error = Some(format!("could not export the view: {e}")),
        }
    }

    pub(super) fn export_panel(&mut self, ui: &mut egui::Ui) {
        super::access::heading(ui, "Keep and share", 2);
        ui.horizontal_wrapped(|ui| {
            if ui.button("copy link").on_hover_text("the robot, pose, kind and overlays as a link").clicked() {
                let link = self.share_link();
                ui.ctx().copy_text(link.clone());
                self.notice = Some(format!("copied {link}"));
            }
            let png = ui.add_enabled(self.viewport.is_some(), egui::Button::new("view PNG"));
            if png.clicked()
                && let Err(e) = self.request_export("png")
            {
                self.error = Some(e);
            }
        });
        // Save by a click; copy by the second row (touch screens have no right click) or a
        // right click on the first.
        let mut asked: Option<(TextExport, bool)> = None;
        ui.horizontal_wrapped(|ui| {
            for what in TextExport::ALL {
                let response = ui.button(what.label()).on_hover_text("save the file; right-click copies the text");
                if response.clicked() {
                    asked = Some((what, false));
                } else if response.secondary_clicked() {
                    asked = Some((what, true));
                }
            }
        });
        ui.horizontal_wrapped(|ui| {
            ui.label("copy:");
            for what in TextExport::ALL {
                if ui.button(what.short_label()).clicked() {
                    asked = Some((what, true));
                }
            }
        });
        if let Some((what, copy)) = asked {
            match self.export_text(what) {
                Ok(file) if copy => {
                    ui.ctx().copy_text(String::from_utf8_lossy(&file.bytes).into_owned());
                    self.notice = Some(format!("copied {}", what.label()));
                }
                Ok(file) => self.deliver(file),
                Err(e) => self.error = Some(format!("nothing to export: {e}")),
            }
        }
        #[cfg(not(target_arch = "wasm32"))]
        ui.horizontal(|ui| {
            let label = ui.label("save into");
            ui.add(egui::TextEdit::singleline(&mut self.export_dir).desired_width(160.0)).labelled_by(label.id);
        });
        if let Some(notice) = &self.notice {
            ui.label(egui::RichText::new(notice).small());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exports_carry_the_cli_text() {
        let mut app = JaclabApp::headless().unwrap();
        app.set_json(r#"{"robot": "ur5", "q": [0.1, -1.0, 0.4, -0.8, 1.1, 0.4], "kind": "body"}"#).unwrap();
        let json = app.export_text(TextExport::JacobianJson).unwrap();
        assert_eq!(json.name, "jaclab-ur5-body.json");
        let v: serde_json::Value = serde_json::from_slice(&json.bytes).unwrap();
        let chain = crate::robots::builtin::find("ur5").unwrap().chain(&[]).unwrap();
        let j = chain.body_jacobian(&[0.1, -1.0, 0.4, -0.8, 1.1, 0.4]).unwrap();
        assert_eq!(v["jacobian"][4][2].as_f64().unwrap(), j[(4, 2)]);
        assert_eq!(v["rows"], serde_json::json!(["vx", "vy", "vz", "wx", "wy", "wz"]));
        let csv = String::from_utf8(app.export_text(TextExport::JacobianCsv).unwrap().bytes).unwrap();
        assert!(csv.starts_with("row,shoulder_pan,") || csv.starts_with("row,"), "{csv}");
        assert_eq!(csv.lines().count(), 7);
        assert!(csv.lines().nth(1).unwrap().starts_with("vx,"));
        let tex = String::from_utf8(app.export_text(TextExport::JacobianLatex).unwrap().bytes).unwrap();
        assert!(tex.contains("J^{b} = \\begin{bmatrix}") && tex.contains("\\end{bmatrix}"), "{tex}");
        let analysis = app.export_text(TextExport::AnalysisJson).unwrap();
        let a: serde_json::Value = serde_json::from_slice(&analysis.bytes).unwrap();
        assert_eq!(a["rank"], 6);
        assert!(app.share_link().starts_with("#robot=ur5&q=0.1,-1.0,0.4"));
    }

    #[test]
    fn a_representation_singularity_exports_nothing_and_says_why() {
        let mut app = JaclabApp::headless().unwrap();
        app.set_json(r#"{"robot": "puma560", "q": [0, 0, 0, 0, 0, 0], "kind": "analytical-zyz"}"#).unwrap();
        let err = app.export_text(TextExport::JacobianJson).unwrap_err();
        assert!(err.contains("representation") || err.contains("Euler"), "{err}");
    }

    #[test]
    fn file_names_are_safe() {
        assert_eq!(file_stem("my robot/arm"), "my_robot_arm");
        assert_eq!(file_stem("ur5"), "ur5");
    }
}

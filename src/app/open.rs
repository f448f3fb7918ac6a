//! Opening the user's own robot. Natively: a path typed into the robot panel (a `.urdf`, a
//! folder, a `.zip` or a robot definition `.json`) or files and folders dropped on the window. On the web the page hands
//! over the files of its file input, folder input or a drop (`web/index.html` reads them,
//! [`super::web::jaclab_open_files`] passes them in), as one
//! [`FileSet`](crate::robots::files::FileSet).
//!
//! A robot that fails to load leaves the shown one in place, and the reason is shown.

use eframe::egui;

use super::JaclabApp;
use crate::robots::Robot;
#[cfg(not(target_arch = "wasm32"))]
use crate::robots::files::FileSet;

/// How an uploaded robot is named in the state (a link cannot carry the files themselves).
pub const UPLOAD_PREFIX: &str = "upload:";

/// The home pose: a built-in's first named pose, otherwise [`start_pose`].
pub fn home_pose(spec: &str, robot: &Robot) -> Vec<f64> {
    crate::robots::builtin::find(spec)
        .and_then(|r| r.poses.first())
        .map_or_else(|| start_pose(robot), |(_, q)| q.to_vec())
}

/// The start pose of a robot without named poses: zero, moved inside each joint's limits.
pub fn start_pose(robot: &Robot) -> Vec<f64> {
    crate::robots::start_pose(&robot.chain)
}

impl JaclabApp {
    /// Native: files or folders dropped on the window. One path opens like a typed path; several
    /// become one upload (folders read whole), so a URDF dropped with its meshes finds them.
    #[cfg(not(target_arch = "wasm32"))]
    pub(super) fn open_dropped(&mut self, ctx: &egui::Context) {
        let paths: Vec<std::path::PathBuf> = ctx.input(|i| {
            i.raw.dropped_files.iter().map(|f| f.path().to_owned()).filter(|p| !p.as_os_str().is_empty()).collect()
        });
        match paths.as_slice() {
            [] => {}
            [one] => self.load_robot(&one.to_string_lossy()),
            several => {
                let mut files = FileSet::new("dropped files");
                for path in several {
                    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
                    let added = if path.is_dir() {
                        files.add_dir(path).map_err(|e| e.to_string())
                    } else {
                        std::fs::read(path)
                            .map_err(|e| e.to_string())
                            .and_then(|bytes| files.add(&name, bytes).map_err(|e| e.to_string()))
                    };
                    if let Err(e) = added {
                        self.error = Some(format!("could not read '{}': {e}", path.display()));
                        return;
                    }
                }
                let _ = self.open_files(files);
            }
        }
    }

    /// The "your own robot" part of the robot panel.
    pub(super) fn open_controls(&mut self, ui: &mut egui::Ui) {
        #[cfg(target_arch = "wasm32")]
        ui.horizontal_wrapped(|ui| {
            if ui.button("Open URDF or .zip…").on_hover_text("a .urdf (with its mesh files), or a .zip").clicked() {
                super::web::click_element("jaclab_files");
            }
            if ui.button("Open folder…").on_hover_text("a folder with the URDF and its meshes").clicked() {
                super::web::click_element("jaclab_folder");
            }
        });
        #[cfg(not(target_arch = "wasm32"))]
        ui.horizontal(|ui| {
            ui.add(
                egui::TextEdit::singleline(&mut self.urdf_path)
                    .hint_text(".urdf, folder, .zip or .json")
                    .desired_width(150.0),
            )
            .accessible_name("robot file path");
            if ui.button("Open").clicked() && !self.urdf_path.trim().is_empty() {
                let path = self.urdf_path.trim().to_owned();
                self.load_robot(&path);
            }
        });
        // Phones have nothing to drop from.
        if self.layout().class != super::layout::WidthClass::Narrow {
            ui.label(egui::RichText::new("or drop a URDF, its folder or a .zip here").small());
        }
        if let Some(visuals) = &self.robot.visuals
            && !visuals.missing_meshes.is_empty()
        {
            // A collapsing list rather than a hover, so that touch screens can read it too.
            ui.collapsing(format!("{} mesh files not found", visuals.missing_meshes.len()), |ui| {
                for uri in &visuals.missing_meshes {
                    ui.label(egui::RichText::new(uri).small());
                }
            });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robots::files::FileSet;

    fn meshbot() -> FileSet {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data");
        let mut files = FileSet::new("meshbot.zip");
        files.add("meshbot.zip", std::fs::read(dir.join("meshbot.zip")).unwrap()).unwrap();
        files
    }

    #[test]
    fn an_upload_opens_and_a_bad_one_keeps_the_robot() {
        let mut app = JaclabApp::headless().unwrap();
        app.open_files(meshbot()).unwrap();
        assert_eq!(app.state().robot, "upload:meshbot.zip");
        assert_eq!(app.state().q, vec![0.0; 3]);
        assert!(app.error.is_none());
        let before = app.state().clone();
        let mut bad = FileSet::new("notes");
        bad.add("readme.txt", b"hello".to_vec()).unwrap();
        let err = app.open_files(bad).unwrap_err();
        assert!(err.contains("no .urdf"), "{err}");
        assert_eq!(app.state(), &before);
        // A link to an uploaded robot cannot bring the files back: it says so.
        let mut other = JaclabApp::headless().unwrap();
        other.apply_hash(&app.state().to_hash());
        assert_eq!(other.state().robot, "puma560");
        assert!(other.error.as_deref().is_some_and(|e| e.contains("open its files again")), "{:?}", other.error);
    }

    #[test]
    fn the_start_pose_respects_limits() {
        let text = r#"<robot name="r"><link name="a"/><link name="b"/>
            <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
            <limit lower="0.5" upper="1.0" effort="1" velocity="1"/></joint></robot>"#;
        let chain = crate::robots::urdf::chain_from_str(text, std::path::Path::new("r.urdf"), None, None).unwrap();
        assert_eq!(start_pose(&Robot::new(chain)), vec![0.5]);
    }
}

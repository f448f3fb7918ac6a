//! Robots by link (`#urdf=URL`, optional `&packages=NAME=URL,…`): the URDF is fetched and shown
//! at once with generated geometry, its meshes are fetched after the first frame with it
//! (each reference becomes one URL by [`RemoteUrdf::mesh_url`]'s rule), and when the last one
//! has arrived the robot is drawn with them, in place.
//!
//! The fetching itself is the page's (`web.rs`); here the app keeps what it asked for
//! ([`JaclabApp::take_fetch_requests`]) and takes the answers ([`JaclabApp::fetched`]), so the
//! whole flow runs, and is tested, natively too. A failed URDF fetch names the URL and the HTTP
//! status and keeps the robot; failed meshes are named and drawn as boxes.

use std::collections::BTreeMap;
use std::sync::Arc;

use super::JaclabApp;
use super::robot_source::{Prepared, RobotSource, URL_PREFIX, UrdfOrigin};
use crate::robots::files::FileSet;
use crate::robots::remote::{RemoteUrdf, resolve_url};
use crate::robots::urdf::model::UrdfGeometry;

/// At most this many mesh files are fetched for one robot by link (a URDF naming more is
/// drawn with the first ones, and the rest are reported missing).
pub const MAX_REMOTE_MESHES: usize = 1000;

/// A robot being fetched.
#[derive(Debug)]
pub struct RemoteLoad {
    as_given: String,
    /// The `packages` overrides as the link gave them.
    packages: String,
    remote: RemoteUrdf,
    stage: Stage,
}

#[derive(Debug)]
enum Stage {
    /// Waiting for the URDF; `rest` is the fragment to apply once it is shown.
    Urdf { rest: String },
    /// Shown; the meshes (URL → the references that name it) are fetched after the next frame.
    MeshesDue { meshes: BTreeMap<String, Vec<String>> },
    /// Fetching meshes: those still out, the files so far, what failed.
    Meshes { out: BTreeMap<String, Vec<String>>, files: FileSet, failed: Vec<String> },
}

impl JaclabApp {
    /// Starts showing the URDF at `as_given` (relative to the page or absolute), with package
    /// overrides `packages` (`NAME=URL,…`); `rest` (more fragment) is applied once it is shown.
    pub(super) fn start_remote(&mut self, as_given: &str, packages: &str, rest: String) {
        let page = self.page_address.clone();
        let lower = as_given.to_ascii_lowercase();
        let url = if lower.starts_with("http://") || lower.starts_with("https://") {
            Some(as_given.to_owned())
        } else {
            page.as_deref().and_then(|p| resolve_url(p, as_given))
        };
        let Some(url) = url else {
            self.error =
                Some(format!("the link's URDF '{as_given}' is relative, and there is no page to resolve it against"));
            return;
        };
        let remote = RemoteUrdf::parse_packages(page.as_deref().unwrap_or(&url), packages)
            .and_then(|p| RemoteUrdf::new(&url, p));
        match remote {
            Ok(remote) => {
                if self.remote.as_ref().is_some_and(|r| r.remote == remote && matches!(r.stage, Stage::Urdf { .. })) {
                    return;
                }
                self.fetch_requests.push(remote.url().to_owned());
                self.remote = Some(RemoteLoad {
                    as_given: as_given.to_owned(),
                    packages: packages.to_owned(),
                    remote,
                    stage: Stage::Urdf { rest },
                });
            }
            Err(e) => self.error = Some(format!("could not open the link's URDF: {e}")),
        }
    }

    /// URLs the app wants fetched (taken: each is asked for once).
    pub fn take_fetch_requests(&mut self) -> Vec<String> {
        std::mem::take(&mut self.fetch_requests)
    }

    /// How many fetches are out (the URDF or meshes of a robot by link).
    pub fn loading(&self) -> usize {
        match self.remote.as_ref().map(|r| &r.stage) {
            Some(Stage::Urdf { .. }) => 1,
            Some(Stage::MeshesDue { meshes }) => meshes.len(),
            Some(Stage::Meshes { out, .. }) => out.len(),
            None => 0,
        }
    }

    /// Whether the URDF of a link is still on its way (the page is not `ready` before it is
    /// shown or has failed).
    pub fn waiting_for_urdf(&self) -> bool {
        matches!(self.remote.as_ref().map(|r| &r.stage), Some(Stage::Urdf { .. }))
    }

    /// The URIs of meshes not found: not among the files, or (robots by link) not fetched,
    /// leaving out those still on their way.
    pub fn missing_meshes(&self) -> Vec<String> {
        let Some(visuals) = &self.robot.visuals else { return Vec::new() };
        let pending: Vec<&String> = match self.remote.as_ref().map(|r| &r.stage) {
            Some(Stage::MeshesDue { meshes }) => meshes.values().flatten().collect(),
            Some(Stage::Meshes { out, .. }) => out.values().flatten().collect(),
            _ => Vec::new(),
        };
        visuals.missing_meshes.iter().filter(|m| !pending.contains(m)).cloned().collect()
    }

    /// A fetch finished: `url` and its bytes, or why not (`HTTP 404 Not Found`, a network error).
    pub fn fetched(&mut self, url: &str, result: Result<Vec<u8>, String>) {
        let Some(mut load) = self.remote.take() else { return };
        match &mut load.stage {
            Stage::Urdf { rest } if url == load.remote.url() => {
                let rest = std::mem::take(rest);
                match result
                    .map_err(|e| format!("could not fetch {url}: {e}"))
                    .and_then(|bytes| self.show_remote(&load, bytes))
                {
                    Ok(meshes) => {
                        if !meshes.is_empty() {
                            load.stage = Stage::MeshesDue { meshes };
                            self.remote = Some(load);
                        }
                        self.apply_hash(&rest);
                        self.robot_arrived_for_step();
                    }
                    // The previous robot stays.
                    Err(e) => {
                        self.step_waiting_for_robot = None;
                        self.error = Some(e);
                    }
                }
            }
            Stage::Meshes { out, files, failed } => {
                if out.remove(url).is_some() {
                    match result {
                        Ok(bytes) => {
                            if let Err(e) = files.add(&RemoteUrdf::file_path(url), bytes) {
                                failed.push(format!("{url} ({e})"));
                            }
                        }
                        Err(e) => failed.push(format!("{url} ({e})")),
                    }
                }
                if out.is_empty() {
                    let files = std::mem::replace(files, FileSet::new(""));
                    let failed = std::mem::take(failed);
                    self.show_meshes(files, &failed);
                    return;
                }
                self.remote = Some(load);
            }
            _ => self.remote = Some(load),
        }
    }

    /// Shows the fetched URDF; returns the meshes to fetch (URL → references).
    fn show_remote(&mut self, load: &RemoteLoad, bytes: Vec<u8>) -> Result<BTreeMap<String, Vec<String>>, String> {
        let mut files = FileSet::new(load.remote.url());
        files.add(&RemoteUrdf::file_path(load.remote.url()), bytes).map_err(|e| e.to_string())?;
        let origin =
            UrdfOrigin::Url { as_given: load.as_given.clone(), remote: load.remote.clone(), files: Arc::new(files) };
        let label = format!("{URL_PREFIX}{}", load.as_given);
        let prepared =
            Prepared::urdf(label, origin).map_err(|e| format!("could not open {}: {e}", load.remote.url()))?;
        let mut meshes: BTreeMap<String, Vec<String>> = BTreeMap::new();
        if let Some(u) = prepared.source.urdf() {
            for link in &u.document.model().links {
                for visual in &link.visuals {
                    if let UrdfGeometry::Mesh { filename, .. } = &visual.geometry
                        && let Some(url) = load.remote.mesh_url(filename)
                        && (meshes.len() < MAX_REMOTE_MESHES || meshes.contains_key(&url))
                    {
                        let refs = meshes.entry(url).or_default();
                        if !refs.contains(filename) {
                            refs.push(filename.clone());
                        }
                    }
                }
            }
        }
        self.adopt(prepared);
        self.state.packages = load.packages.clone();
        Ok(meshes)
    }

    /// Called after each frame drawn: starts the mesh fetches that wait for the first frame.
    pub(super) fn after_frame_drawn(&mut self) {
        let Some(load) = self.remote.as_mut() else { return };
        if let Stage::MeshesDue { meshes } = &mut load.stage {
            let out = std::mem::take(meshes);
            self.fetch_requests.extend(out.keys().cloned());
            let mut files = FileSet::new(load.remote.url());
            if let Some(u) = self.source.urdf()
                && let UrdfOrigin::Url { files: fetched, .. } = &u.origin
            {
                for path in fetched.paths() {
                    let _ = files.add(path, fetched.get(path).unwrap_or_default().to_vec());
                }
            }
            load.stage = Stage::Meshes { out, files, failed: Vec::new() };
        }
    }

    /// Redraws the robot by link with its meshes, in place.
    fn show_meshes(&mut self, files: FileSet, failed: &[String]) {
        let Some(current) = self.source.urdf() else { return };
        if !matches!(current.origin, UrdfOrigin::Url { .. }) {
            return; // the user opened another robot meanwhile
        }
        match current.with_files(Arc::new(files)) {
            Ok((source, robot)) => {
                let label = self.state.robot.clone();
                self.adopt_in_place(Prepared { label, source: RobotSource::Urdf(Box::new(source)), robot });
                if !failed.is_empty() {
                    self.notice = Some(format!(
                        "could not fetch {} mesh files, drawn as boxes: {}",
                        failed.len(),
                        failed.join("; ")
                    ));
                }
            }
            Err(e) => self.error = Some(format!("could not use the fetched meshes: {e}")),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(path: &str) -> Vec<u8> {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("web/robots/jaclab_sample_description");
        std::fs::read(root.join(path)).unwrap()
    }

    #[test]
    fn a_robot_by_link_arrives_then_its_meshes() {
        let mut app = JaclabApp::headless().unwrap();
        app.page_address = Some("http://127.0.0.1:8080/index.html".to_owned());
        app.apply_hash("#urdf=robots/jaclab_sample_description/urdf/two_arms.urdf&tip=right_tool0&q=0.1,0.2,0.3,0.4");
        assert_eq!(app.state().robot, "puma560", "nothing changes before the URDF arrives");
        assert!(app.waiting_for_urdf());
        let asked = app.take_fetch_requests();
        let urdf_url = "http://127.0.0.1:8080/robots/jaclab_sample_description/urdf/two_arms.urdf";
        assert_eq!(asked, [urdf_url]);
        app.fetched(urdf_url, Ok(sample("urdf/two_arms.urdf")));
        assert!(app.error.is_none(), "{:?}", app.error);
        assert_eq!(app.state().robot, "url:robots/jaclab_sample_description/urdf/two_arms.urdf");
        assert_eq!(app.state().tip.as_deref(), Some("right_tool0"), "the rest of the link applies");
        assert_eq!(app.state().q, [0.1, 0.2, 0.3, 0.4]);
        assert!(app.missing_meshes().is_empty(), "meshes on their way are not missing");
        assert!(app.take_fetch_requests().is_empty(), "meshes wait for the first frame");
        app.after_frame_drawn();
        let meshes = app.take_fetch_requests();
        assert!(
            !meshes.is_empty()
                && meshes
                    .iter()
                    .all(|u| u.starts_with("http://127.0.0.1:8080/robots/jaclab_sample_description/meshes/")),
            "{meshes:?}"
        );
        assert_eq!(app.loading(), meshes.len());
        let (last, first) = meshes.split_last().unwrap();
        for url in first {
            let path = url.split("jaclab_sample_description/").nth(1).unwrap();
            app.fetched(url, Ok(sample(path)));
        }
        app.fetched(last, Err("HTTP 404 Not Found".to_owned()));
        assert_eq!(app.loading(), 0);
        assert_eq!(app.state().q, [0.1, 0.2, 0.3, 0.4], "the pose is kept when the meshes arrive");
        assert_eq!(app.missing_meshes().len(), 1, "{:?}", app.missing_meshes());
        assert!(
            app.notice.as_deref().is_some_and(|n| n.contains("HTTP 404") && n.contains(last.as_str())),
            "{:?}",
            app.notice
        );
        // The link restores the robot by link.
        let hash = app.state().to_hash();
        assert!(
            hash.starts_with("urdf=robots/jaclab_sample_description/urdf/two_arms.urdf&base=world&tip=right_tool0&q="),
            "{hash}"
        );
    }

    #[test]
    fn a_robot_picked_while_a_link_loads_wins() {
        let mut app = JaclabApp::headless().unwrap();
        app.page_address = Some("http://127.0.0.1:8080/".to_owned());
        app.apply_hash("urdf=robots/jaclab_sample_description/urdf/two_arms.urdf");
        let asked = app.take_fetch_requests();
        app.load_robot("ur5");
        assert!(!app.waiting_for_urdf());
        app.fetched(&asked[0], Ok(sample("urdf/two_arms.urdf")));
        assert_eq!(app.state().robot, "ur5", "the late URDF does not replace the user's choice");
    }

    #[test]
    fn a_failed_urdf_fetch_keeps_the_robot_and_says_why() {
        let mut app = JaclabApp::headless().unwrap();
        app.page_address = Some("https://course.example/lab/".to_owned());
        app.apply_hash("urdf=arm.urdf");
        let asked = app.take_fetch_requests();
        assert_eq!(asked, ["https://course.example/lab/arm.urdf"]);
        app.fetched(&asked[0], Err("HTTP 404 Not Found".to_owned()));
        assert_eq!(app.state().robot, "puma560");
        assert!(!app.waiting_for_urdf());
        let error = app.error.clone().unwrap_or_default();
        assert!(error.contains("https://course.example/lab/arm.urdf") && error.contains("HTTP 404"), "{error}");
        // Not a URDF at all: also kept, also said.
        app.apply_hash("urdf=page.html");
        let asked = app.take_fetch_requests();
        app.fetched(&asked[0], Ok(b"<html><body>Not here</body></html>".to_vec()));
        assert_eq!(app.state().robot, "puma560");
        assert!(app.error.as_deref().is_some_and(|e| e.contains("not a URDF")), "{:?}", app.error);
    }
}

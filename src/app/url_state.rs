//! What is shown, as the URL fragment that restores it: `#robot=puma560&q=…&kind=geometric&…`.
//!
//! Keys: `robot` (a built-in name, a path natively, `upload:NAME` for opened files, which a link
//! cannot carry), `urdf` (robots by link: a URDF's URL, relative to the page or absolute) with
//! `packages=NAME=URL,…`, `def` (a robot defined in the app, [`RobotDefinition::to_compact`]),
//! `file` (the URDF shown inside an opened folder or `.zip`), `base`, `tip` (links of a URDF),
//! `params` (a built-in's parameters), `q`, `kind`, `frame`, `point`, `show`, `rows` (`wv` for
//! `[ω; v]`), `build` (the construction step), and for a lesson `lesson` (a built-in name or a
//! URL), `step` (from 1; without it a student resumes where they left off), `embed=1` and
//! `host=ORIGIN` (course pages allowed to command the app, [`super::course`]); the display's `theme` and `motion` ([`super::display`]). Numbers are written in shortest round-trip form, so a
//! link restores the same pose to the bit.

use super::JaclabApp;
use super::open::UPLOAD_PREFIX;
use super::robot_source::{DEFINED_PREFIX, URL_PREFIX};
use crate::kinematics::conventions::RowOrder;
use crate::kinematics::{JacobianKind, ReferenceFrame};
use crate::render::show::Show;
use crate::robots::definition::RobotDefinition;

/// What the user is looking at: enough to restore the view.
#[derive(Debug, Clone, PartialEq)]
pub struct AppState {
    /// A built-in name, a path (native), `upload:NAME`, `url:URL` or `defined:NAME`.
    pub robot: String,
    /// Built-in parameter values (in the robot's parameter order).
    pub params: Vec<f64>,
    /// The URDF shown inside an opened folder, `.zip` or upload (its path there); `None` for
    /// robots that are not URDFs.
    pub urdf: Option<String>,
    /// The base link of a URDF robot.
    pub base: Option<String>,
    /// The tip link of a URDF robot.
    pub tip: Option<String>,
    /// Robots by link: the `packages` overrides as given (`NAME=URL,…`).
    pub packages: String,
    /// A robot defined in the app.
    pub definition: Option<RobotDefinition>,
    /// Joint values.
    pub q: Vec<f64>,
    /// Joint rates for the twist arrows.
    pub qdot: Vec<f64>,
    /// The Jacobian shown.
    pub kind: JacobianKind,
    /// Axes of the geometric Jacobian.
    pub frame: ReferenceFrame,
    /// Reference point in tool coordinates (geometric and analytical kinds).
    pub point: [f64; 3],
    /// Overlays of the 3-D view.
    pub show: Show,
    /// The order the matrix rows are shown and exported in.
    pub row_order: RowOrder,
    /// Construction mode: the step shown (from 1), or off.
    pub build_step: Option<usize>,
}

impl AppState {
    /// The state as a URL fragment (without `#`). Numbers are written in shortest round-trip
    /// form, so restoring gives the same pose.
    pub fn to_hash(&self) -> String {
        let list = |v: &[f64]| v.iter().map(|x| format!("{x:?}")).collect::<Vec<_>>().join(",");
        let mut parts = Vec::new();
        if let Some(url) = self.robot.strip_prefix(URL_PREFIX) {
            parts.push(format!("urdf={}", encode(url)));
            if !self.packages.is_empty() {
                parts.push(format!("packages={}", encode_keeping(&self.packages, ",=:")));
            }
        } else if let Some(definition) = &self.definition {
            parts.push(format!("def={}", definition.to_compact()));
        } else {
            parts.push(format!("robot={}", encode(&self.robot)));
            if let Some(urdf) = &self.urdf {
                parts.push(format!("file={}", encode(urdf)));
            }
        }
        if let Some(base) = &self.base {
            parts.push(format!("base={}", encode(base)));
        }
        if let Some(tip) = &self.tip {
            parts.push(format!("tip={}", encode(tip)));
        }
        parts.push(format!("q={}", list(&self.q)));
        if !self.params.is_empty() {
            parts.push(format!("params={}", list(&self.params)));
        }
        parts.push(format!("kind={}", self.kind.name()));
        if self.frame == ReferenceFrame::Tool {
            parts.push("frame=tool".to_owned());
        }
        if self.point != [0.0; 3] {
            parts.push(format!("point={}", list(&self.point)));
        }
        parts.push(format!("show={}", self.show.names().join(",")));
        if self.row_order != RowOrder::LinearFirst {
            parts.push(format!("rows={}", self.row_order.name()));
        }
        if let Some(step) = self.build_step {
            parts.push(format!("build={step}"));
        }
        parts.join("&")
    }
}

/// Percent-encodes what a fragment value must not contain.
pub fn encode(text: &str) -> String {
    encode_keeping(text, "")
}

/// [`encode`], keeping the characters of `keep` as they are.
fn encode_keeping(text: &str, keep: &str) -> String {
    let mut out = String::new();
    for b in text.bytes() {
        match b {
            b'A'..=b'Z' | b'a'..=b'z' | b'0'..=b'9' | b'-' | b'_' | b'.' | b'/' | b'~' => out.push(char::from(b)),
            b if keep.as_bytes().contains(&b) => out.push(char::from(b)),
            _ => out.push_str(&format!("%{b:02X}")),
        }
    }
    out
}

/// Undoes percent-encoding (a `%` not followed by two hex digits stays).
pub fn decode(text: &str) -> String {
    let bytes = text.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%'
            && let Some(hex) = text.get(i + 1..i + 3)
            && let Ok(b) = u8::from_str_radix(hex, 16)
        {
            out.push(b);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// The `key=value` pairs of a fragment, values still encoded.
pub struct Fragment {
    fields: Vec<(String, String)>,
}

impl Fragment {
    /// Splits `hash` (with or without `#`).
    pub fn parse(hash: &str) -> Self {
        let hash = hash.trim_start_matches('#');
        let fields = hash
            .split('&')
            .filter(|p| !p.is_empty())
            .map(|pair| {
                let (key, value) = pair.split_once('=').unwrap_or((pair, ""));
                (decode(key), value.to_owned())
            })
            .collect();
        Self { fields }
    }

    /// The decoded value of `key` (the last one given).
    pub fn get(&self, key: &str) -> Option<String> {
        self.raw(key).map(decode)
    }

    /// Every decoded value of `key`, in order.
    pub fn all(&self, key: &str) -> Vec<String> {
        self.fields.iter().filter(|(k, _)| k == key).map(|(_, v)| decode(v)).collect()
    }

    /// The value of `key` as written (still percent-encoded).
    pub fn raw(&self, key: &str) -> Option<&str> {
        self.fields.iter().rev().find(|(k, _)| k == key).map(|(_, v)| v.as_str())
    }

    /// The fragment without `keys`, for applying the rest later.
    pub fn without(&self, keys: &[&str]) -> String {
        self.fields
            .iter()
            .filter(|(k, _)| !keys.contains(&k.as_str()))
            .map(|(k, v)| format!("{k}={v}"))
            .collect::<Vec<_>>()
            .join("&")
    }
}

impl JaclabApp {
    /// The URL fragment of what is shown: the lesson and step (and `embed=1`) first when a
    /// lesson is open, then [`AppState::to_hash`].
    pub fn hash(&self) -> String {
        let state = self.state.to_hash();
        match &self.lesson {
            Some(run) => {
                // The step sets these; the link says them even at their defaults, so that it
                // restores what the student changed after the step.
                let mut defaults = String::new();
                if self.state.build_step.is_none() {
                    defaults.push_str("&build=off");
                }
                if self.state.frame == ReferenceFrame::Base {
                    defaults.push_str("&frame=base");
                }
                if self.state.point == [0.0; 3] {
                    defaults.push_str("&point=0.0,0.0,0.0");
                }
                let embed = if self.embed { "&embed=1" } else { "" };
                let hosts: String = self.course.hosts.iter().map(|h| format!("&host={}", encode(h))).collect();
                let lesson = match &run.data {
                    Some(data) => format!("lessondata={data}"),
                    None => format!("lesson={}", encode(&run.lesson.name)),
                };
                format!(
                    "{lesson}&step={}{embed}{hosts}&{state}{defaults}{}{}",
                    run.step,
                    self.display.hash_part(),
                    self.quality.hash_part()
                )
            }
            None => format!("{state}{}{}", self.display.hash_part(), self.quality.hash_part()),
        }
    }

    /// Applies a URL fragment written by [`AppState::to_hash`] (or typed by hand). Unknown keys
    /// are ignored; a bad value leaves that part of the state as it was and is reported. A
    /// `urdf=URL` starts fetching the robot (web); the rest of the fragment is applied when
    /// it has arrived.
    pub fn apply_hash(&mut self, hash: &str) {
        let fragment = Fragment::parse(hash);
        let numbers = |text: &str| -> Result<Vec<f64>, String> {
            text.split(',')
                .filter(|t| !t.is_empty())
                .map(|t| crate::units::parse_number("q", t).map_err(|e| e.to_string()))
                .collect()
        };
        let mut problems: Vec<String> = Vec::new();
        // Display preferences first: they hold whatever else the link waits for.
        let mut display = self.display.apply_link(fragment.get("theme").as_deref(), fragment.get("motion").as_deref());
        if let Some(text) = fragment.get("quality") {
            match super::render_quality::QualityChoice::parse(&text) {
                Some(choice) => self.quality.choice = choice,
                None => display.push(format!("quality ({text:?}: auto, full or fast)")),
            }
        }
        let hosts = fragment.all("host");
        let bad_hosts =
            if hosts.is_empty() { Vec::new() } else { self.course.set_hosts(hosts.iter().map(String::as_str)) };
        let link_problems: Vec<String> = display
            .into_iter()
            .chain(bad_hosts.into_iter().map(|h| format!("host ({h:?} is not an http(s) origin)")))
            .collect();
        if !link_problems.is_empty() {
            self.error = Some(format!("ignored bad link values: {}", link_problems.join(", ")));
        }
        let lesson_data = fragment.raw("lessondata").map(str::to_owned);
        let lesson = fragment.get("lesson").map(|name| (name, false)).or(lesson_data.map(|d| (d, true)));
        if let Some((lesson, is_data)) = lesson {
            let step = match fragment.get("step").map(|s| s.trim().parse::<usize>()) {
                None => Ok(1),
                Some(Ok(k)) if k >= 1 => Ok(k),
                Some(_) => Err(()),
            };
            // Without `step` a student coming back resumes where they left off.
            self.lesson_step_given = fragment.get("step").is_some();
            match step {
                Ok(step) if is_data => {
                    if let Err(e) = self.open_lesson_data(&lesson, step) {
                        self.error = Some(e);
                    }
                }
                Ok(step) => self.open_lesson(&lesson, step),
                Err(()) => problems.push("step".to_owned()),
            }
            self.embed = fragment.get("embed").is_some_and(|e| e == "1" || e == "true");
            if self.error.is_some() {
                return;
            }
            // A lesson by URL: the rest of the link applies once the lesson has set its step.
            if let Some(pending) = self.pending_lesson.as_mut() {
                pending.rest = fragment.without(&["lesson", "lessondata", "step", "embed", "host"]);
                return;
            }
            // A step whose robot by link is on its way: the rest applies once it is shown.
            if self.step_waiting_for_robot.is_some() {
                self.rest_after_robot = fragment.without(&["lesson", "lessondata", "step", "embed", "host"]);
                return;
            }
        }
        if let Some(url) = fragment.get("urdf") {
            let packages = fragment.get("packages").unwrap_or_default();
            let shown =
                self.state.robot.strip_prefix(URL_PREFIX) == Some(url.as_str()) && self.state.packages == packages;
            if !shown {
                self.start_remote(
                    &url,
                    &packages,
                    fragment.without(&["urdf", "packages", "lesson", "lessondata", "step", "embed"]),
                );
                return;
            }
        } else if let Some(compact) = fragment.raw("def") {
            match RobotDefinition::from_compact(compact) {
                Ok(definition) if self.state.definition.as_ref() != Some(&definition) => {
                    if let Err(e) = self.show_definition(definition, false) {
                        problems.push(format!("def ({e})"));
                    }
                }
                Ok(_) => {}
                Err(e) => problems.push(format!("def ({e})")),
            }
        } else if let Some(robot) = fragment.get("robot")
            && robot != self.state.robot
        {
            if let Some(name) = robot.strip_prefix(UPLOAD_PREFIX) {
                self.error =
                    Some(format!("the link shows '{name}', which was opened from files: open its files again"));
                return;
            }
            if robot.starts_with(DEFINED_PREFIX) {
                self.error = Some(format!("the link names '{robot}' without its definition (def=…)"));
                return;
            }
            // A link is untrusted: it names a built-in, never a file or folder on this machine
            // (found by fuzzing: `robot=..` made the native app read the folder above, ~15 s).
            // Files come by URL (`urdf=…`) or through Open….
            if crate::robots::builtin::find(&robot).is_none() {
                self.error = Some(format!(
                    "the link names robot '{robot}', which is not a built-in: open its files with Open…, or link them with urdf=URL"
                ));
                return;
            }
            self.load_robot(&robot);
        }
        let (file, base, tip) = (fragment.get("file"), fragment.get("base"), fragment.get("tip"));
        let changes = |now: &Option<String>, asked: &Option<String>| asked.is_some() && asked != now;
        let repick =
            changes(&self.state.urdf, &file) || changes(&self.state.base, &base) || changes(&self.state.tip, &tip);
        if repick && let Err(e) = self.repick_chain(file.as_deref(), base.as_deref(), tip.as_deref()) {
            problems.push(format!("chain ({e})"));
        }
        if let Some(params) = fragment.get("params") {
            match numbers(&params) {
                Ok(v) if v.len() == self.state.params.len() => {
                    self.state.params = v;
                    self.rebuild_with_params();
                }
                _ => problems.push("params".to_owned()),
            }
        }
        if let Some(q) = fragment.get("q") {
            match numbers(&q) {
                Ok(v) if self.robot.chain.check_q(&v).is_ok() => self.state.q = v,
                _ => problems.push("q".to_owned()),
            }
        }
        if let Some(kind) = fragment.get("kind") {
            match JacobianKind::from_name(&kind) {
                Some(k) => self.state.kind = k,
                None => problems.push("kind".to_owned()),
            }
        }
        if let Some(frame) = fragment.get("frame") {
            self.state.frame = if frame == "tool" { ReferenceFrame::Tool } else { ReferenceFrame::Base };
        }
        if let Some(point) = fragment.get("point") {
            match numbers(&point) {
                Ok(v) if v.len() == 3 && v.iter().all(|x| x.is_finite()) => self.state.point = [v[0], v[1], v[2]],
                _ => problems.push("point".to_owned()),
            }
        }
        if let Some(show) = fragment.get("show") {
            match Show::parse(&show) {
                Ok(s) => self.state.show = s,
                Err(_) => problems.push("show".to_owned()),
            }
        }
        if let Some(rows) = fragment.get("rows") {
            match RowOrder::from_name(&rows) {
                Some(order) => self.state.row_order = order,
                None => problems.push("rows".to_owned()),
            }
        }
        if let Some(build) = fragment.get("build") {
            match build.trim().parse::<usize>() {
                _ if build == "off" => self.state.build_step = None,
                Ok(k) if k >= 1 && k <= self.construction_steps() => self.state.build_step = Some(k),
                _ => problems.push("build".to_owned()),
            }
        }
        if !problems.is_empty() {
            self.error = Some(format!("ignored bad link values: {}", problems.join(", ")));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_link_never_opens_a_file_or_folder_of_this_machine() {
        for robot in ["..", ".", "/", "tests/data/meshbot", "Cargo.toml"] {
            let mut app = JaclabApp::headless().unwrap();
            let before = app.state().clone();
            app.apply_hash(&format!("robot={robot}&q=0.1"));
            assert_eq!(app.state().robot, before.robot, "{robot}");
            assert!(app.error.as_deref().is_some_and(|e| e.contains("not a built-in")), "{robot}: {:?}", app.error);
        }
    }

    #[test]
    fn the_url_fragment_round_trips_the_state() {
        let mut app = JaclabApp::headless().unwrap();
        app.apply_hash("#robot=ur5&q=0.1,-1.2,pi/4,0.3,0.5,0.6&kind=body&show=arm,screws");
        assert!(app.error.is_none(), "{:?}", app.error);
        assert_eq!(app.state().robot, "ur5");
        assert_eq!(app.state().q, vec![0.1, -1.2, std::f64::consts::FRAC_PI_4, 0.3, 0.5, 0.6]);
        assert_eq!(app.state().kind, JacobianKind::Body);
        assert!(app.state().show.screws && app.state().show.arm && !app.state().show.axes);
        let hash = app.state().to_hash();
        let mut other = JaclabApp::headless().unwrap();
        other.apply_hash(&hash);
        assert_eq!(other.state(), app.state());
        // Bad values are reported and leave the rest alone.
        other.apply_hash("q=1,2&kind=sideways");
        assert_eq!(other.state().q, app.state().q);
        assert!(other.error.as_deref().is_some_and(|e| e.contains("q") && e.contains("kind")));
        assert_eq!(encode("a b&c"), "a%20b%26c");
        assert_eq!(decode("a%20b%26c"), "a b&c");
    }

    #[test]
    fn a_defined_robot_travels_in_the_link() {
        let mut app = JaclabApp::headless().unwrap();
        app.apply_hash("def=dh;standard;exercise%203;r,0,pi/2,0.4,0;r,0.5,0,0,0;p,0,0,0,0.1,0,0.5&q=0.1,0.2,0.3");
        assert!(app.error.is_none(), "{:?}", app.error);
        assert_eq!(app.state().robot, "defined:exercise 3");
        assert_eq!(app.robot.chain.dof_count(), 3);
        assert_eq!(app.state().q, [0.1, 0.2, 0.3]);
        let hash = app.state().to_hash();
        assert!(hash.starts_with("def=dh;standard;exercise%203;r,0.0,1.5707963267948966,0.4,0.0;"), "{hash}");
        let mut other = JaclabApp::headless().unwrap();
        other.apply_hash(&hash);
        assert_eq!(other.state(), app.state());
        assert_eq!(other.jacobian().unwrap(), app.jacobian().unwrap());
        // A bad definition is reported; the robot stays.
        other.apply_hash("def=dh;standard;x;r,0,zero,0,0");
        assert_eq!(other.state().robot, "defined:exercise 3");
        assert!(other.error.as_deref().is_some_and(|e| e.contains("joints[0][1]")), "{:?}", other.error);
    }
}

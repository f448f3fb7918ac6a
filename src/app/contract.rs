//! The app's side of the page contract (`window.jaclab.state()` and `.set()` in
//! `web/index.html`), the same natively so that tests can drive it.

use serde_json::{Value, json};

use super::JaclabApp;
use super::robot_source::{Prepared, RobotSource};
use crate::kinematics::JacobianKind;

/// The keys `set()` takes.
const SET_KEYS: [&str; 11] =
    ["lesson", "step", "robot", "urdf", "base", "tip", "q", "kind", "build_step", "row_order", "map"];

/// The map window asked for by `set({map})`: `None` closes it.
type MapRequest = Option<(usize, usize, Option<crate::kinematics::dexterity::Measure>, Option<usize>)>;

/// Reads `set({map: {joints: [I, J], measure?, size?}})` (joints from 1) against `chain`.
fn map_request(value: &Value, chain: &crate::kinematics::Chain) -> Result<MapRequest, String> {
    if value.is_null() {
        return Ok(None);
    }
    let usage = "set(): map is null or {joints: [I, J], measure, size} with joints numbered from 1";
    let object = value.as_object().ok_or(usage)?;
    if let Some(key) = object.keys().find(|k| !["joints", "measure", "size"].contains(&k.as_str())) {
        return Err(format!("set(): map has no key '{key}' ({usage})"));
    }
    let joints: Vec<u64> = object.get("joints").and_then(|j| serde_json::from_value(j.clone()).ok()).ok_or(usage)?;
    let n = chain.dof_count() as u64;
    let [i, j] = joints[..] else { return Err(usage.to_owned()) };
    if !(1..=n).contains(&i) || !(1..=n).contains(&j) {
        return Err(format!("set(): map joints must be 1 to {n}, got [{i}, {j}]"));
    }
    if i == j {
        return Err(format!("set(): the map needs two different joints, got [{i}, {j}]"));
    }
    let names = "manipulability, sigma-min, condition, log-manipulability";
    let measure = match object.get("measure") {
        None | Some(Value::Null) => None,
        Some(Value::String(name)) => Some(
            crate::kinematics::dexterity::Measure::from_name(name)
                .ok_or_else(|| format!("set(): unknown measure '{name}' ({names})"))?,
        ),
        Some(other) => return Err(format!("set(): map measure is a name ({names}), not {other}")),
    };
    let size = match object.get("size") {
        None => None,
        Some(v) => Some(
            v.as_u64()
                .map(|s| s as usize)
                .filter(|s| super::map_panel::SIZES.contains(s))
                .ok_or("set(): map size is 64, 128 or 256")?,
        ),
    };
    Ok(Some((i as usize - 1, j as usize - 1, measure, size)))
}

impl JaclabApp {
    /// What is shown, as the JSON object of `window.jaclab.state()`: `robot`, `q`, `kind`,
    /// `rows`, `jacobian` (rows of n numbers), `singular_values`, `manipulability`, `singular`,
    /// `backend`, `gpu_restarts` (how often the GPU was lost and the view started again); for URDF robots `urdf` (the URDF shown, its path inside the upload or
    /// folder), `urdfs` (all of them), `base`, `tip` and `tips` (every valid tip below the
    /// base, sorted; `null`/empty for other robots); plus `analysis_rows` (the rows the
    /// singularity read-outs use), `missing_meshes` (mesh URIs not found), `tip_dofs` (each
    /// tip's degrees of freedom), `notes` (what was chosen or tolerated while loading),
    /// `loading` (files still being fetched, big meshes still being read), `lit_column` (the Jacobian column lit by a tap,
    /// 0-based, or `null`), `error` (the app's error line, or `null`), `row_order` (`vw`: the
    /// order of `rows` and `jacobian` here, always), `display_row_order` (the order the panel
    /// and exports use), `build_step` (construction mode's step, from 1, or `null`) with
    /// `construction_steps`, `lesson` and `step` (the open lesson, or `null`) and
    /// `finite_difference_gap` (max |J − FD| while the finite-difference view is on), `map`
    /// (the map window: `joints` from 1, `names`, `measure`, `size`, `progress` 0 to 1,
    /// `x_range`, `y_range`, `singular_curves` (their number once done), `compute_ms` (time spent
    /// computing it, not counting the frames between slices), `error`; or `null`),
    /// `snap` (`from`, `to`, `distance`, `t` 0 to 1, `lost_direction` `[v; ω]`,
    /// `null_space_preview`; or `null`) and `self_motion` (`rows`, `index`, `poses`,
    /// `tool_drift`; or `null`).
    pub fn state_json(&self) -> String {
        let jacobian = self.jacobian().ok().map(|j| {
            (0..j.nrows()).map(|r| (0..j.ncols()).map(|c| j[(r, c)]).collect::<Vec<f64>>()).collect::<Vec<_>>()
        });
        let analysis = self.analysis().ok();
        let urdf = self.source.urdf();
        let tips: Vec<&str> = urdf.map(|u| u.tips.iter().map(|t| t.link.as_str()).collect()).unwrap_or_default();
        let tip_dofs: serde_json::Map<String, Value> =
            urdf.map(|u| u.tips.iter().map(|t| (t.link.clone(), t.dofs.into())).collect()).unwrap_or_default();
        let mut value = json!({
            "robot": self.state.robot,
            "q": self.state.q,
            "kind": self.state.kind.name(),
            "rows": self.state.kind.row_labels(),
            "jacobian": jacobian,
            "singular_values": analysis.as_ref().map(|a| a.singular_values.clone()),
            "manipulability": analysis.as_ref().map(|a| a.manipulability),
            "singular": analysis.as_ref().map(|a| a.singular),
            "backend": self.backend,
            "gpu_restarts": self.gpu_restarts,
            "urdf": urdf.map(|u| u.urdf.clone()),
            "urdfs": urdf.map(|u| u.urdfs.clone()).unwrap_or_default(),
            "base": urdf.map(|u| u.base.clone()),
            "tip": urdf.map(|u| u.tip.clone()),
            "tips": tips,
            "analysis_rows": analysis.as_ref().map(|a| a.rows.name()),
            "missing_meshes": self.missing_meshes(),
            "tip_dofs": tip_dofs,
            "notes": self.notes,
            "loading": self.loading() + self.library.reading().len() + self.library.waiting() + usize::from(self.upload.is_some()),
            "lit_column": self.lit_column,
            "error": self.error,
            "row_order": "vw",
            "display_row_order": self.state.row_order.name(),
            "build_step": self.state.build_step,
            "construction_steps": self.construction_steps(),
            "lesson": self.lesson.as_ref().map(|r| r.lesson.name.clone()),
            "step": self.lesson.as_ref().map(|r| r.step),
            "finite_difference_gap": self.finite_difference_gap(),
            "map": self.map.as_ref().map(|m| {
                let names = self.robot.chain.dof_names();
                let spec = m.spec();
                json!({
                    "joints": [m.x + 1, m.y + 1],
                    "names": [names.get(m.x), names.get(m.y)],
                    "measure": m.measure.name(),
                    "size": m.size,
                    "progress": m.progress(),
                    "compute_ms": m.compute_ms(),
                    "x_range": spec.and_then(|s| s.x_range).map(|r| [r.0, r.1]),
                    "y_range": spec.and_then(|s| s.y_range).map(|r| [r.0, r.1]),
                    "singular_curves": m.map().map(|map| map.singular_curves.len()),
                    "error": m.error(),
                })
            }),
            "snap": self.snap.as_ref().map(|r| json!({
                "from": r.from,
                "to": r.to,
                "distance": r.distance,
                "t": r.t,
                "lost_direction": r.lost,
                "null_space_preview": r.preview,
            })),
            "self_motion": self.self_motion.as_ref().map(|p| json!({
                "rows": p.rows.name(),
                "index": p.index,
                "poses": p.poses.len(),
                "tool_drift": {"position": p.drift.0, "orientation": p.drift.1},
            })),
            "camera": {
                "yaw": self.camera.yaw,
                "pitch": self.camera.pitch,
                "zoom": self.camera.zoom,
                "pan": [self.camera.pan.0, self.camera.pan.1],
            },
            "announcement": self.narrator.announcer.shown().trim_end(),
            "course": self.course.to_json(),
            "display": {
                "theme": self.display.theme.name(),
                "reduced_motion": self.display.reduce_motion,
                "dark": self.ctx.as_ref().map(|c| c.global_style().visuals.dark_mode),
                "high_contrast": self.ctx.as_ref().map(|c| super::theme::is_high_contrast(&c.global_style().visuals)),
                "quality": self.quality.to_json(),
            },
            "accessibility_mirror": super::access::mirror_json(),
        });
        // (Beyond what one json! takes.)
        if let Value::Object(map) = &mut value {
            map.insert("snap_search".to_owned(), json!(self.snap_search_progress()));
            map.insert("frames".to_owned(), json!(self.ctx.as_ref().map(|c| c.cumulative_frame_nr())));
        }
        value.to_string()
    }

    /// `window.jaclab.set({lesson, step, robot, urdf, base, tip, q, kind, build_step,
    /// row_order, map})`: any subset, applied in that order (`map`: `{joints: [I, J], measure,
    /// size}` opens or changes the map window, `null` closes it) (a lesson's step first, so the other keys
    /// change what the step shows; a lesson by URL is set alone). Everything is checked before
    /// anything changes, against what the step will show: an unknown robot, URDF or link, a
    /// wrong number of joint values, an unknown kind or a step out of range is a readable
    /// error and leaves what is shown as it was. A new `robot` starts a fresh view; a new `urdf`, `base` or `tip` keeps
    /// the camera and the joint values whose names match.
    pub fn set_json(&mut self, json: &str) -> Result<(), String> {
        let value: Value = serde_json::from_str(json).map_err(|e| format!("not JSON: {e}"))?;
        let object = value.as_object().ok_or("set() takes an object such as {\"q\": [0, 1]}")?;
        if let Some(key) = object.keys().find(|k| !SET_KEYS.contains(&k.as_str())) {
            return Err(format!("set(): unknown key '{key}' (keys: {})", SET_KEYS.join(", ")));
        }
        let text = |key: &str| -> Result<Option<&str>, String> {
            match object.get(key) {
                None | Some(Value::Null) => Ok(None),
                Some(Value::String(s)) => Ok(Some(s.as_str())),
                Some(_) => Err(format!("set(): '{key}' must be a string")),
            }
        };
        let step = match object.get("step") {
            None | Some(Value::Null) => None,
            Some(v) => {
                Some(v.as_u64().filter(|k| *k >= 1).ok_or("set(): 'step' must be a whole number from 1")? as usize)
            }
        };
        // A lesson given whole (a lesson file's object, as the editor writes it) is set alone.
        if let Some(lesson @ Value::Object(_)) = object.get("lesson") {
            if object.keys().any(|k| k != "lesson" && k != "step") {
                return Err(
                    "set(): a lesson object is set alone ({lesson, step}); set the rest once lesson() shows it"
                        .to_owned(),
                );
            }
            self.open_lesson_text("the lesson set by the page", &lesson.to_string(), step.unwrap_or(1))
                .map_err(|e| format!("set(): {e}"))?;
            // (Nothing else asks for the frame that shows it: without this the page kept the
            // old lesson until an input came.)
            if let Some(ctx) = &self.ctx {
                ctx.request_repaint();
            }
            return Ok(());
        }
        let build_step = match object.get("build_step") {
            None => None,
            Some(Value::Null) => Some(None),
            Some(v) => Some(Some(
                v.as_u64().filter(|k| *k >= 1).ok_or("set(): 'build_step' must be a whole number from 1 or null")?
                    as usize,
            )),
        };
        let row_order = match text("row_order")? {
            None => None,
            Some(s) => Some(
                crate::kinematics::conventions::RowOrder::from_name(s)
                    .ok_or_else(|| format!("set(): row_order is 'vw' or 'wv', not '{s}'"))?,
            ),
        };
        let kind = match text("kind")? {
            Some(kind) => Some(JacobianKind::from_name(kind).ok_or_else(|| format!("unknown kind '{kind}'"))?),
            None => None,
        };
        // The lesson step asked for, resolved (not shown) so the other keys are checked against
        // what it will show.
        let lesson = text("lesson")?;
        let by_url = lesson.filter(|name| !crate::lesson::BUILTIN_LESSONS.iter().any(|(n, _)| n == name));
        if by_url.is_some() && object.keys().any(|k| k != "lesson" && k != "step") {
            return Err(
                "set(): a lesson by URL is set alone ({lesson, step}); set the rest once lesson() shows it".to_owned()
            );
        }
        let target = match (lesson, step) {
            (Some(name), _) if by_url.is_none() => Some(
                crate::lesson::Lesson::builtin(name)
                    .and_then(|l| l.resolve(step.unwrap_or(1)))
                    .map_err(|e| e.to_string())?,
            ),
            (None, Some(step)) => {
                let run = self.lesson.as_ref().ok_or("set(): 'step' needs an open lesson (set 'lesson' too)")?;
                Some(run.lesson.resolve(step).map_err(|e| e.to_string())?)
            }
            _ => None,
        };
        let target_chain = match &target {
            Some(t) => match self.step_chain(t)? {
                Some(chain) => Some(chain),
                // A step on a robot by link not shown yet: it is set alone, as a lesson by URL.
                None if object.keys().any(|k| k != "lesson" && k != "step") => {
                    return Err(format!(
                        "set(): step {} shows a robot by link that is not loaded yet; set the rest once lesson() shows it",
                        t.number
                    ));
                }
                None => None,
            },
            None => None,
        };
        let mut prepared: Option<(Prepared, bool)> = None;
        let target_label = target.as_ref().map(|t| t.robot.label());
        let shown_robot = target_label.as_deref().unwrap_or(self.state.robot.as_str());
        if let Some(robot) = text("robot")?
            && robot != shown_robot
        {
            let fresh = Self::prepare_robot(robot).map_err(|e| format!("could not load '{robot}': {e}"))?;
            prepared = Some((fresh, true));
        }
        let (urdf, base, tip) = (text("urdf")?, text("base")?, text("tip")?);
        if urdf.is_some() || base.is_some() || tip.is_some() {
            let (label, source) = match &prepared {
                Some((p, _)) => (p.label.clone(), &p.source),
                None if target.is_some() => {
                    return Err(format!("'{shown_robot}' is not a URDF robot: it has no URDF, base or tip to pick"));
                }
                None => (self.state.robot.clone(), &self.source),
            };
            let Some(current) = source.urdf() else {
                return Err(format!("'{label}' is not a URDF robot: it has no URDF, base or tip to pick"));
            };
            let (picked, robot) = current.repick(urdf, base, tip).map_err(|e| e.to_string())?;
            let fresh = prepared.as_ref().is_some_and(|(_, fresh)| *fresh);
            prepared = Some((Prepared { label, source: RobotSource::Urdf(Box::new(picked)), robot }, fresh));
        }
        // The chain the rest applies to: the new robot, else the step's, else the one shown.
        let chain = match (&prepared, &target_chain) {
            (Some((p, _)), _) => &p.robot.chain,
            (None, Some(chain)) => chain,
            (None, None) => &self.robot.chain,
        };
        let q = match object.get("q") {
            Some(q) => {
                let q: Vec<f64> = serde_json::from_value(q.clone()).map_err(|e| format!("q: {e}"))?;
                chain.check_q(&q).map_err(|e| e.to_string())?;
                Some(q)
            }
            None => None,
        };
        let final_kind = kind.or(target.as_ref().map(|t| t.kind)).unwrap_or(self.state.kind);
        let steps = chain.joints().len() + usize::from(final_kind.euler_convention().is_some());
        if let Some(Some(k)) = build_step
            && k > steps
        {
            return Err(format!(
                "set(): the {} Jacobian of this robot is built in steps 1 to {steps}",
                final_kind.name()
            ));
        }
        let map = match object.get("map") {
            Some(v) => Some(map_request(v, chain)?),
            None => None,
        };
        // Everything is checked: apply.
        if let Some(name) = lesson {
            let before = self.error.take();
            self.open_lesson(name, step.unwrap_or(1));
            if let Some(e) = self.error.take() {
                self.error = before;
                return Err(e);
            }
        } else if let Some(step) = step {
            self.go_to_step(step)?;
        }
        match prepared {
            Some((p, true)) => self.adopt(p),
            Some((p, false)) => self.adopt_in_place(p),
            None => {}
        }
        if let Some(q) = q {
            self.state.q = q;
        }
        if let Some(kind) = kind {
            self.state.kind = kind;
        }
        if let Some(order) = row_order {
            self.state.row_order = order;
        }
        if let Some(build) = build_step {
            self.state.build_step = build;
        }
        match map {
            Some(Some((x, y, measure, size))) => {
                let view = self.map.get_or_insert_with(|| super::map_panel::MapView::new(&self.robot.chain));
                view.x = x;
                view.y = y;
                view.measure = measure.unwrap_or(view.measure);
                view.size = size.unwrap_or(view.size);
                // state() reports the new map's progress from now on, not the old one's.
                view.invalidate();
            }
            Some(None) => self.map = None,
            None => {}
        }
        // A new robot or kind may have fewer construction steps than the one shown.
        let steps = self.construction_steps();
        if let Some(k) = self.state.build_step.filter(|k| *k > steps) {
            self.state.build_step = Some(k.min(steps));
        }
        if let Some(ctx) = &self.ctx {
            ctx.request_repaint();
        }
        #[cfg(target_arch = "wasm32")]
        {
            self.last_hash = self.hash();
            super::web::write_hash(&self.last_hash);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn state_json_and_set_json() {
        let mut app = JaclabApp::headless().unwrap();
        app.set_json(r#"{"robot": "ur5", "q": [0.1, -1.0, 0.0, -0.8, 1.1, 0.4], "kind": "spatial"}"#).unwrap();
        let v: Value = serde_json::from_str(&app.state_json()).unwrap();
        assert_eq!(v["robot"], "ur5");
        assert_eq!(v["kind"], "spatial");
        assert_eq!(v["rows"], json!(["vx", "vy", "vz", "wx", "wy", "wz"]));
        assert_eq!(v["singular"], true, "UR5 with q3 = 0 is at its elbow singularity");
        assert_eq!((v["urdf"].clone(), v["base"].clone(), v["tip"].clone()), (Value::Null, Value::Null, Value::Null));
        assert_eq!(v["tips"], json!([]));
        let chain = crate::robots::builtin::find("ur5").unwrap().chain(&[]).unwrap();
        let j = chain.spatial_jacobian(&[0.1, -1.0, 0.0, -0.8, 1.1, 0.4]).unwrap();
        assert_eq!(v["jacobian"][2][4].as_f64().unwrap(), j[(2, 4)]);
        assert!(app.set_json(r#"{"q": [1, 2]}"#).is_err());
        assert!(app.set_json(r#"{"kind": "sideways"}"#).is_err());
        assert!(app.set_json(r#"{"robot": "ur6"}"#).is_err());
        assert!(app.set_json(r#"{"tip": "tool0"}"#).unwrap_err().contains("not a URDF robot"));
        assert!(app.set_json(r#"{"tipp": "tool0"}"#).unwrap_err().contains("unknown key 'tipp'"));
        // A bad q with a good robot changes nothing at all.
        assert!(app.set_json(r#"{"robot": "panda", "q": [0, 0]}"#).is_err());
        assert_eq!(app.state().robot, "ur5");
    }
}

//! What the 3-D view hands its GPU side each frame, and what both GPU sides (`view_wgpu`,
//! `view_webgl`) keep between frames: the pictures their targets hold. `viewport` decides
//! what to draw; the sides import this module, not `viewport`.

use std::borrow::Cow;

use eframe::egui;

use crate::render::camera::OrbitCamera;
use crate::render::scene::{MeshLibrary, Scene};

/// Mesh bytes sent to the GPU per frame: a 1 M-triangle mesh (84 MB) goes in six frames.
pub const UPLOAD_BYTES_PER_FRAME: u64 = 16 << 20;

/// What one frame of the view draws, for either GPU side.
#[derive(Clone, Copy)]
pub(super) struct ViewFrame<'a> {
    /// The scene.
    pub scene: &'a Scene,
    /// Its file meshes.
    pub library: &'a MeshLibrary,
    /// The camera.
    pub camera: &'a OrbitCamera,
    /// Where in the UI (points).
    pub rect: egui::Rect,
    /// Size in pixels of the picture (the rectangle's on screen times the render scale).
    pub width: u32,
    /// Size in pixels of the picture.
    pub height: u32,
    /// The picture is a reduced one of a moving view (`render_quality`): drawn with one sample
    /// per pixel.
    pub reduced: bool,
    /// Where a moving view is reduced, the size of its reduced picture: a GPU side that draws
    /// a changed full picture between frames (`view_webgl` on a software renderer) shows this
    /// one meanwhile, and a still view warms its target (`Viewport::warm`).
    pub interim: Option<(u32, u32)>,
}

impl<'a> ViewFrame<'a> {
    /// The target this picture is drawn into: its size, with `samples` per pixel for a full
    /// picture and one for a reduced one.
    pub fn target_size(&self, samples: u32) -> TargetSize {
        (self.width, self.height, if self.reduced { 1 } else { samples })
    }

    /// The scene the GPU side draws: a reduced picture draws big meshes' stand-ins of fewer
    /// triangles (`render::simplify`: on a software renderer the vertices cost as much as the
    /// pixels). What the target holds is still told by [`ViewFrame::scene`].
    pub fn drawn_scene(&self) -> Cow<'a, Scene> {
        match self.reduced.then(|| self.scene.simplified(self.library)).flatten() {
            Some(scene) => Cow::Owned(scene),
            None => Cow::Borrowed(self.scene),
        }
    }
}

/// The picture's size in pixels for a view of `rect` (points) at `density` render pixels per
/// point (at least one pixel each way).
pub(super) fn picture_size(rect: egui::Rect, density: f32) -> (u32, u32) {
    (((rect.width() * density).round() as u32).max(1), ((rect.height() * density).round() as u32).max(1))
}

/// What a view's target holds: the scene and camera last drawn into it. A frame where neither
/// changed (a hover, a panel's numbers, a lesson's text) shows that picture again instead of
/// drawing it anew: the same pixels without the 3-D work, which is most of such a frame where
/// the browser renders in software.
#[derive(Debug, Clone, Default)]
pub(super) struct LastPicture(Option<(Scene, OrbitCamera)>);

impl LastPicture {
    /// `view`'s picture.
    pub fn of(view: &ViewFrame<'_>) -> Self {
        Self(Some((view.scene.clone(), *view.camera)))
    }

    /// Whether this is `view`'s picture.
    pub fn is(&self, view: &ViewFrame<'_>) -> bool {
        self.0.as_ref().is_some_and(|(scene, camera)| scene == view.scene && camera == view.camera)
    }

    /// Takes `view`'s picture as the one drawn.
    pub fn set(&mut self, view: &ViewFrame<'_>) {
        *self = Self::of(view);
    }
}

/// A target's size: width and height in pixels, samples per pixel.
pub(super) type TargetSize = (u32, u32, u32);

/// A target of a GPU side (`T`) and the picture it holds.
#[derive(Debug)]
pub(super) struct Held<T> {
    /// The target.
    pub target: T,
    /// What it holds.
    pub picture: LastPicture,
    size: TargetSize,
}

/// The two targets a view keeps: the one shown, and the other size's (the still picture's
/// while a reduced one is shown, and the other way round). Without the second, every start and
/// end of a drag on a software renderer would make a target anew: on WebGL2 that asks
/// synchronous questions (limits, the framebuffer's status), each a wait for the GPU process;
/// on both, the first draw into a fresh target pays for it being cleared and, in SwiftShader,
/// for compiling the pipelines for its sample count.
#[derive(Debug)]
pub(super) struct Targets<T> {
    shown: Option<Held<T>>,
    other: Option<Held<T>>,
}

impl<T> Default for Targets<T> {
    fn default() -> Self {
        Self { shown: None, other: None }
    }
}

impl<T> Targets<T> {
    /// The target shown, when there is one.
    #[cfg(any(test, all(target_arch = "wasm32", feature = "webgl")))]
    pub fn shown(&self) -> Option<&Held<T>> {
        self.shown.as_ref()
    }

    /// Whether a target of `size` holds `view`'s picture.
    #[cfg(any(test, all(target_arch = "wasm32", feature = "webgl")))]
    pub fn holds(&self, size: TargetSize, view: &ViewFrame<'_>) -> bool {
        [&self.shown, &self.other].into_iter().flatten().any(|h| h.size == size && h.picture.is(view))
    }

    /// The target for which `pick` is true (shown or not).
    #[cfg(any(test, all(target_arch = "wasm32", feature = "webgl")))]
    pub fn find(&mut self, pick: impl Fn(&T) -> bool) -> Option<&mut Held<T>> {
        [&mut self.shown, &mut self.other].into_iter().flatten().find(|h| pick(&h.target))
    }

    /// Makes the shown target one of `size`: the shown one when it is that, else the other one
    /// when it is, else a new one from `make` (the stale other one given to `free`). The one
    /// shown before is kept as the other.
    pub fn show(
        &mut self,
        size: TargetSize,
        make: impl FnOnce() -> Result<T, String>,
        free: impl FnOnce(T),
    ) -> Result<&mut Held<T>, String> {
        if self.shown.as_ref().is_none_or(|h| h.size != size) {
            let other = match self.other.take() {
                Some(other) if other.size == size => other,
                stale => {
                    if let Some(stale) = stale {
                        free(stale.target);
                    }
                    Held { target: make()?, picture: LastPicture::default(), size }
                }
            };
            self.other = self.shown.replace(other);
        }
        self.shown.as_mut().ok_or_else(|| "no target".to_owned())
    }

    /// Whether the shown target or the other one is of `size`.
    #[cfg(any(test, all(target_arch = "wasm32", feature = "webgl")))]
    pub fn has(&self, size: TargetSize) -> bool {
        [&self.shown, &self.other].into_iter().flatten().any(|h| h.size == size)
    }

    /// Takes `target`, of `size` and made elsewhere (between frames), as the other target, the
    /// stale other one given to `free`; the shown one stays.
    #[cfg(any(test, all(target_arch = "wasm32", feature = "webgl")))]
    pub fn put_other(&mut self, size: TargetSize, target: T, free: impl FnOnce(T)) {
        if let Some(stale) = self.other.take() {
            free(stale.target);
        }
        self.other = Some(Held { target, picture: LastPicture::default(), size });
    }

    /// The other target, made of `size` when it is not (a stale one given to `free`), leaving
    /// the shown one as it is; `None` when the shown target is of `size` already.
    pub fn other(
        &mut self,
        size: TargetSize,
        make: impl FnOnce() -> Result<T, String>,
        free: impl FnOnce(T),
    ) -> Result<Option<&mut Held<T>>, String> {
        if self.shown.as_ref().is_some_and(|h| h.size == size) {
            return Ok(None);
        }
        if self.other.as_ref().is_none_or(|h| h.size != size) {
            if let Some(stale) = self.other.take() {
                free(stale.target);
            }
            self.other = Some(Held { target: make()?, picture: LastPicture::default(), size });
        }
        Ok(self.other.as_mut())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_two_sizes_of_a_drag_are_made_once_and_swapped_after() {
        let mut targets: Targets<u32> = Targets::default();
        let mut made = 0;
        let mut freed = Vec::new();
        let make = |made: &mut u32| {
            *made += 1;
            Ok::<u32, String>(*made)
        };
        let full = (800, 600, 4);
        let reduced = (400, 300, 1);
        assert_eq!(targets.show(full, || make(&mut made), |t| freed.push(t)).map(|h| h.target), Ok(1));
        assert_eq!(targets.show(reduced, || make(&mut made), |t| freed.push(t)).map(|h| h.target), Ok(2));
        // Back and forth: no new target.
        for _ in 0..3 {
            assert_eq!(targets.show(full, || make(&mut made), |t| freed.push(t)).map(|h| h.target), Ok(1));
            assert_eq!(targets.show(reduced, || make(&mut made), |t| freed.push(t)).map(|h| h.target), Ok(2));
        }
        assert_eq!(made, 2);
        // A new window size: the other (stale) target is freed, the shown one kept as the other.
        assert_eq!(targets.show((1000, 600, 4), || make(&mut made), |t| freed.push(t)).map(|h| h.target), Ok(3));
        assert_eq!(freed, vec![1]);
        assert_eq!(targets.shown().map(|h| h.target), Some(3));
        // The other target asked for beside the shown one.
        assert!(targets.other((1000, 600, 4), || make(&mut made), |t| freed.push(t)).unwrap().is_none());
        assert_eq!(
            targets.other((500, 300, 1), || make(&mut made), |t| freed.push(t)).unwrap().map(|h| h.target),
            Some(4)
        );
        assert_eq!(freed, vec![1, 2]);
        assert_eq!(targets.show((500, 300, 1), || make(&mut made), |t| freed.push(t)).map(|h| h.target), Ok(4));
        assert_eq!(made, 4);
        // A failed make leaves nothing half made.
        let failed = targets.show((1, 1, 1), || Err("too big".to_owned()), |t| freed.push(t)).map(|h| h.target);
        assert_eq!(failed, Err("too big".to_owned()));
        assert_eq!(targets.shown().map(|h| h.target), Some(4));
    }

    #[test]
    fn a_target_made_elsewhere_becomes_the_other_one_and_frees_the_stale_one() {
        let mut targets: Targets<u32> = Targets::default();
        let mut freed = Vec::new();
        let (full, reduced, bigger) = ((800, 600, 4), (400, 300, 1), (1000, 700, 4));
        assert_eq!(targets.show(full, || Ok(1), |t| freed.push(t)).map(|h| h.target), Ok(1));
        assert_eq!(targets.show(reduced, || Ok(2), |t| freed.push(t)).map(|h| h.target), Ok(2));
        assert!(targets.has(full) && targets.has(reduced) && !targets.has(bigger));
        // The window grew: the full picture's target of the new size, made between frames.
        targets.put_other(bigger, 3, |t| freed.push(t));
        assert_eq!(freed, vec![1]);
        assert!(targets.has(bigger) && targets.has(reduced) && !targets.has(full));
        assert_eq!(targets.shown().map(|h| h.target), Some(2));
        // It is the other one now: asked for, it is not made again; shown, it swaps in.
        let other = targets.other(bigger, || Ok(99), |t| freed.push(t)).unwrap().map(|h| h.target);
        assert_eq!(other, Some(3));
        assert_eq!(targets.show(bigger, || Ok(99), |t| freed.push(t)).map(|h| h.target), Ok(3));
        assert_eq!(freed, vec![1]);
    }

    #[test]
    fn a_picture_is_found_in_the_target_of_its_size_that_holds_it() {
        use crate::render::camera::OrbitCamera;
        use crate::render::scene::{MeshLibrary, Scene};
        let (scene, library) = (Scene::default(), MeshLibrary::default());
        let camera = OrbitCamera::framing(&[-1.0; 3].into(), &[1.0; 3].into(), 1.0, 0.3, 0.4);
        let rect = egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(800.0, 600.0));
        let view = ViewFrame {
            scene: &scene,
            library: &library,
            camera: &camera,
            rect,
            width: 800,
            height: 600,
            reduced: false,
            interim: Some((400, 300)),
        };
        let moved = OrbitCamera { yaw: 1.0, ..camera };
        let other_view = ViewFrame { camera: &moved, ..view };
        let (full, reduced) = ((800, 600, 4), (400, 300, 1));
        let mut targets: Targets<u32> = Targets::default();
        targets.show(full, || Ok(1), |_| {}).unwrap();
        targets.show(reduced, || Ok(2), |_| {}).unwrap();
        assert!(!targets.holds(full, &view), "nothing drawn yet");
        targets.find(|t| *t == 1).unwrap().picture.set(&view);
        assert!(targets.holds(full, &view), "the full target, not shown, holds it");
        assert!(!targets.holds(reduced, &view), "the reduced one does not");
        assert!(!targets.holds(full, &other_view), "another camera's picture is another");
        assert!(targets.find(|t| *t == 3).is_none());
    }
}

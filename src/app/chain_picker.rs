//! The chain pickers of a URDF robot: which URDF of the folder or upload, which base link, which
//! tip link (each with the degrees of freedom of its chain). A change rebuilds the chain in
//! place ([`JaclabApp::repick_chain`]): the camera stays and joint values are kept where joint
//! names match. Below them, one line per notice: which tip was chosen from which candidates,
//! and what the file had that ROS's parser tolerates.

use eframe::egui;

use super::JaclabApp;
use super::robot_panel::shorten;

/// What the user picked this frame.
enum Pick {
    Urdf(String),
    Base(String),
    Tip(String),
}

impl JaclabApp {
    pub(super) fn chain_picker(&mut self, ui: &mut egui::Ui) {
        let Some(source) = self.source.urdf() else { return };
        let mut pick = None;
        ui.label(egui::RichText::new("Chain").strong());
        if source.urdfs.len() > 1 {
            egui::ComboBox::from_label("URDF").selected_text(shorten(&source.urdf, 30)).show_ui(ui, |ui| {
                for urdf in &source.urdfs {
                    if ui.selectable_label(*urdf == source.urdf, urdf).clicked() && *urdf != source.urdf {
                        pick = Some(Pick::Urdf(urdf.clone()));
                    }
                }
            });
        }
        egui::ComboBox::from_label("base").selected_text(shorten(&source.base, 30)).show_ui(ui, |ui| {
            for base in &source.bases {
                if ui.selectable_label(*base == source.base, base).clicked() && *base != source.base {
                    pick = Some(Pick::Base(base.clone()));
                }
            }
        });
        let dofs = self.robot.chain.dof_count();
        egui::ComboBox::from_label("tip").selected_text(format!("{} ({dofs} DOF)", shorten(&source.tip, 26))).show_ui(
            ui,
            |ui| {
                for tip in &source.tips {
                    let text = format!("{} ({} DOF)", tip.link, tip.dofs);
                    if ui.selectable_label(tip.link == source.tip, text).clicked() && tip.link != source.tip {
                        pick = Some(Pick::Tip(tip.link.clone()));
                    }
                }
            },
        );
        for note in &self.notes {
            ui.label(egui::RichText::new(note).small().color(ui.visuals().warn_fg_color));
        }
        let result = match pick {
            Some(Pick::Urdf(u)) => self.repick_chain(Some(&u), None, None),
            Some(Pick::Base(b)) => self.repick_chain(None, Some(&b), None),
            Some(Pick::Tip(t)) => self.repick_chain(None, None, Some(&t)),
            None => Ok(()),
        };
        if let Err(e) = result {
            self.error = Some(e);
        }
    }
}

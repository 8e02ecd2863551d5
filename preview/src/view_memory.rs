//! The camera and the environment the preview window showed each material
//! with, kept in a file of the user's state directory
//! (`$XDG_STATE_HOME/mdl-preview/views.json` on Linux), so that a material
//! shown again, in this window or a later one, is seen as it was left.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

/// How the window shows a material, apart from the material itself.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RememberedView {
    pub target: [f32; 3],
    pub yaw: f32,
    pub pitch: f32,
    pub distance: f32,
    pub environment_rotation_degrees: f32,
    pub environment_intensity: f32,
    pub exposure: f32,
}

/// The most materials remembered; the least recently shown go first.
pub const REMEMBERED: usize = 500;

#[derive(Debug, Default, Serialize, Deserialize)]
struct Stored {
    /// By key ([`ViewMemory::key`]): when it was last shown (a counter)
    /// and how.
    views: BTreeMap<String, (u64, RememberedView)>,
}

/// The remembered views, and the file they are kept in (none keeps them
/// for this window only).
#[derive(Debug, Default)]
pub struct ViewMemory {
    file: Option<PathBuf>,
    stored: Stored,
}

impl ViewMemory {
    /// The file's views; a missing file is no views, and a file that cannot
    /// be read is said (it is written anew when a view is saved).
    pub fn load(file: Option<PathBuf>) -> ViewMemory {
        let stored = match &file {
            Some(path) => match std::fs::read_to_string(path) {
                Ok(text) => serde_json::from_str(&text).unwrap_or_else(|error| {
                    eprintln!(
                        "mdl-preview: {} is not a file of remembered views ({error}); it starts anew",
                        path.display()
                    );
                    Stored::default()
                }),
                Err(_) => Stored::default(),
            },
            None => Stored::default(),
        };
        ViewMemory { file, stored }
    }

    /// Where views are kept by default: `mdl-preview/views.json` in the
    /// user's state directory (the local data directory where a platform
    /// has no state directory).
    pub fn default_file() -> Option<PathBuf> {
        dirs::state_dir()
            .or_else(dirs::data_local_dir)
            .map(|dir| dir.join("mdl-preview").join("views.json"))
    }

    /// The key of a material of a module file.
    pub fn key(module: &Path, material: &str) -> String {
        format!("{}::{material}", module.display())
    }

    /// How `key` was last shown.
    pub fn get(&self, key: &str) -> Option<RememberedView> {
        self.stored.views.get(key).map(|(_, view)| *view)
    }

    /// Remembers how `key` is shown, forgetting the least recently shown
    /// material beyond [`REMEMBERED`].
    pub fn remember(&mut self, key: &str, view: RememberedView) {
        let next = self
            .stored
            .views
            .values()
            .map(|(used, _)| used + 1)
            .max()
            .unwrap_or(0);
        self.stored.views.insert(key.to_string(), (next, view));
        while self.stored.views.len() > REMEMBERED {
            let oldest = self
                .stored
                .views
                .iter()
                .min_by_key(|(_, (used, _))| *used)
                .map(|(key, _)| key.clone());
            match oldest {
                Some(oldest) => self.stored.views.remove(&oldest),
                None => break,
            };
        }
    }

    /// Writes the views to the file, whole or not at all (through a
    /// temporary file beside it).
    pub fn save(&self) -> Result<(), String> {
        let Some(path) = &self.file else {
            return Ok(());
        };
        let failed =
            |error: std::io::Error| format!("cannot keep the views in {}: {error}", path.display());
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir).map_err(failed)?;
        }
        let text = serde_json::to_string(&self.stored).expect("views serialize");
        let temporary = path.with_extension(format!("json.{}", std::process::id()));
        std::fs::write(&temporary, text).map_err(failed)?;
        std::fs::rename(&temporary, path).map_err(failed)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn view(yaw: f32) -> RememberedView {
        RememberedView {
            target: [0.0, -0.18, 0.0],
            yaw,
            pitch: 0.15,
            distance: 4.3,
            environment_rotation_degrees: 90.0,
            environment_intensity: 2.0,
            exposure: -1.0,
        }
    }

    #[test]
    fn views_are_kept_per_material_across_windows() {
        let dir = std::env::temp_dir().join(format!("mdl-preview-views-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let file = dir.join("state/views.json");
        let key = ViewMemory::key(Path::new("/w/scene/main.mdl"), "plastic");
        let other = ViewMemory::key(Path::new("/w/scene/main.mdl"), "metal");
        let mut memory = ViewMemory::load(Some(file.clone()));
        assert_eq!(memory.get(&key), None);
        memory.remember(&key, view(0.5));
        memory.remember(&other, view(1.5));
        memory.save().unwrap();
        let again = ViewMemory::load(Some(file.clone()));
        assert_eq!(again.get(&key), Some(view(0.5)));
        assert_eq!(again.get(&other), Some(view(1.5)));
        // A broken file starts anew.
        std::fs::write(&file, "{ not json").unwrap();
        assert_eq!(ViewMemory::load(Some(file)).get(&key), None);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn the_least_recently_shown_material_is_forgotten_first() {
        let mut memory = ViewMemory::load(None);
        for index in 0..REMEMBERED {
            memory.remember(&format!("m{index}"), view(index as f32));
        }
        // Shown again: now the most recent.
        memory.remember("m0", view(0.0));
        memory.remember("new", view(9.0));
        assert!(memory.get("m0").is_some());
        assert!(memory.get("m1").is_none());
        assert!(memory.get("new").is_some());
        assert!(memory.save().is_ok(), "no file, nothing to write");
    }
}

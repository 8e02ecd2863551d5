//! uv-tilesets (sections 2.3, 20.3): a texture path whose file name holds
//! `<UDIM>`, `<UVTILE0>` or `<UVTILE1>` names the files of one directory
//! whose names match the marker's pattern, each the tile of a (u, v)
//! index. The directory is the one the path resolves to as 2.2 resolves a
//! file (beside the module for `./` and `../`, else beside the module,
//! then from a search root's top), in the first search root that holds a
//! matching file.
//!
//! A frame sequence marker (`<#>`, `<##>`, ... of MDL 1.7, section 2.3.3
//! of the newer specification) may stand in the same name when the
//! caller asks for a frame: it matches that frame's number with at most
//! as many digits as the marker has `#`s, leading zeros allowed.

use std::collections::BTreeMap;

use crate::input::ResourceFile;
use crate::modules::file_resolution::CurrentModule;

pub const MARKERS: [&str; 3] = ["<UDIM>", "<UVTILE0>", "<UVTILE1>"];

/// The uv-tileset marker in a path, if any.
pub fn marker_of(path: &str) -> Option<&'static str> {
    MARKERS.into_iter().find(|marker| path.contains(marker))
}

/// The files of a uv-tileset: each tile's (u, v) index and the canonical
/// paths that map to it (more than one is an error), in the search root
/// `root`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TilesetFiles {
    pub root: usize,
    pub tiles: BTreeMap<(i64, i64), Vec<String>>,
}

/// A uv-tileset resolved to one file per tile, in the search root `root`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ResolvedTileset {
    pub root: usize,
    pub tiles: Vec<ResolvedTile>,
}

/// A tile's (u, v) index and the canonical path of its file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ResolvedTile {
    pub u: i64,
    pub v: i64,
    pub canonical: String,
}

/// Why a tileset's directory cannot be named.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TilesetPathError {
    RelativeWithoutModule,
    AboveSearchRoot,
}

/// The files of the uv-tileset `path` (written in the module at
/// `current`), `Ok(None)` where no file matches. With `frame`, a sequence
/// marker in the name matches that frame's number.
pub fn find_tiles(
    roots: &[BTreeMap<String, ResourceFile>],
    current: Option<CurrentModule>,
    path: &str,
    frame: Option<u32>,
) -> Result<Option<TilesetFiles>, TilesetPathError> {
    let Some(marker) = marker_of(path) else {
        return Ok(None);
    };
    let (directory, name) = match path.rsplit_once('/') {
        Some((directory, name)) => (format!("{directory}/"), name),
        None => (String::new(), path),
    };
    let Some((prefix, suffix)) = name.split_once(marker) else {
        return Ok(None);
    };
    for (only_root, directory) in candidate_directories(current, &directory)? {
        for (root, files) in roots.iter().enumerate() {
            if only_root.is_some_and(|only| only != root) {
                continue;
            }
            let mut tiles: BTreeMap<(i64, i64), Vec<String>> = BTreeMap::new();
            for canonical in files.keys() {
                let Some(file_name) = canonical.strip_prefix(directory.as_str()) else {
                    continue;
                };
                if file_name.contains('/') {
                    continue;
                }
                if let Some(tile) = tile_of(file_name, prefix, suffix, marker, frame) {
                    tiles.entry(tile).or_default().push(canonical.clone());
                }
            }
            if !tiles.is_empty() {
                return Ok(Some(TilesetFiles { root, tiles }));
            }
        }
    }
    Ok(None)
}

/// The directories to look in, in the order 2.2 resolves a file there,
/// each with the one search root it is confined to, if any.
fn candidate_directories(
    current: Option<CurrentModule>,
    directory: &str,
) -> Result<Vec<(Option<usize>, String)>, TilesetPathError> {
    if let Some(absolute) = directory.strip_prefix('/') {
        return Ok(vec![(None, format!("/{absolute}"))]);
    }
    if directory.starts_with("./") || directory.starts_with("../") {
        let current = current.ok_or(TilesetPathError::RelativeWithoutModule)?;
        let mut parts: Vec<&str> = current
            .directory
            .split('/')
            .filter(|p| !p.is_empty())
            .collect();
        for segment in directory.trim_end_matches('/').split('/') {
            match segment {
                "." => {}
                ".." => {
                    parts.pop().ok_or(TilesetPathError::AboveSearchRoot)?;
                }
                other => parts.push(other),
            }
        }
        let normalized = if parts.is_empty() {
            "/".to_string()
        } else {
            format!("/{}/", parts.join("/"))
        };
        return Ok(vec![(Some(current.root), normalized)]);
    }
    let mut candidates = Vec::new();
    if let Some(current) = current {
        candidates.push((
            Some(current.root),
            format!("{}{directory}", current.directory),
        ));
    }
    candidates.push((None, format!("/{directory}")));
    Ok(candidates)
}

/// The (u, v) index a file name stands for under a tileset pattern.
fn tile_of(
    name: &str,
    prefix: &str,
    suffix: &str,
    marker: &str,
    frame: Option<u32>,
) -> Option<(i64, i64)> {
    let rest = strip_prefix_pattern(name, prefix, frame)?;
    let middle = strip_suffix_pattern(rest, suffix, frame)?;
    match marker {
        "<UDIM>" => {
            if middle.len() != 4 || !middle.bytes().all(|b| b.is_ascii_digit()) {
                return None;
            }
            let number: i64 = middle.parse().ok()?;
            (number >= 1001).then(|| ((number - 1001) % 10, (number - 1001) / 10))
        }
        _ => {
            let rest = middle.strip_prefix("_u")?;
            let (u, v) = rest.split_once("_v")?;
            let integer = |text: &str| -> Option<i64> {
                let digits = text.strip_prefix('-').unwrap_or(text);
                (!digits.is_empty() && digits.bytes().all(|b| b.is_ascii_digit()))
                    .then(|| text.parse().ok())
                    .flatten()
            };
            let (u, v) = (integer(u)?, integer(v)?);
            if marker == "<UVTILE1>" {
                Some((u - 1, v - 1))
            } else {
                Some((u, v))
            }
        }
    }
}

/// A sequence marker `<#...#>` in a part of a name: the text before it,
/// the count of `#`s and the text after it.
fn sequence_marker(part: &str) -> Option<(&str, usize, &str)> {
    let start = part.find("<#")?;
    let hashes = part[start + 1..].bytes().take_while(|b| *b == b'#').count();
    let end = start + 1 + hashes;
    (part.as_bytes().get(end) == Some(&b'>')).then(|| (&part[..start], hashes, &part[end + 1..]))
}

/// Whether `digits` is the frame's number in at most `width` digits.
fn is_frame(digits: &str, width: usize, frame: u32) -> bool {
    !digits.is_empty()
        && digits.len() <= width
        && digits.bytes().all(|b| b.is_ascii_digit())
        && digits.parse::<u64>().ok() == Some(u64::from(frame))
}

/// `name` without the leading `pattern`, whose sequence marker (when a
/// frame is asked for) matches the frame's number.
fn strip_prefix_pattern<'n>(name: &'n str, pattern: &str, frame: Option<u32>) -> Option<&'n str> {
    let (Some(frame), Some((before, width, after))) = (frame, sequence_marker(pattern)) else {
        return name.strip_prefix(pattern);
    };
    let rest = name.strip_prefix(before)?;
    (1..=width.min(rest.len())).find_map(|digits| {
        let remainder = rest[digits..].strip_prefix(after)?;
        is_frame(&rest[..digits], width, frame).then_some(remainder)
    })
}

/// `name` without the trailing `pattern`, as [`strip_prefix_pattern`].
fn strip_suffix_pattern<'n>(name: &'n str, pattern: &str, frame: Option<u32>) -> Option<&'n str> {
    let (Some(frame), Some((before, width, after))) = (frame, sequence_marker(pattern)) else {
        return name.strip_suffix(pattern);
    };
    let rest = name.strip_suffix(after)?;
    (1..=width.min(rest.len())).find_map(|digits| {
        let cut = rest.len() - digits;
        let remainder = rest.get(..cut)?.strip_suffix(before)?;
        is_frame(rest.get(cut..)?, width, frame).then_some(remainder)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tile_names_follow_each_convention() {
        // Section 2.3's table: (0, 0) and (1, 0) under each marker.
        assert_eq!(
            tile_of("example1001.png", "example", ".png", "<UDIM>", None),
            Some((0, 0))
        );
        assert_eq!(
            tile_of("example1012.png", "example", ".png", "<UDIM>", None),
            Some((1, 1))
        );
        assert_eq!(
            tile_of("example_u01_v00.png", "example", ".png", "<UVTILE0>", None),
            Some((1, 0))
        );
        assert_eq!(
            tile_of("example_u1_v1.png", "example", ".png", "<UVTILE1>", None),
            Some((0, 0))
        );
        assert_eq!(
            tile_of("example_u-1_v2.png", "example", ".png", "<UVTILE0>", None),
            Some((-1, 2))
        );
        assert_eq!(
            tile_of("example1000.png", "example", ".png", "<UDIM>", None),
            None
        );
        assert_eq!(
            tile_of("example101.png", "example", ".png", "<UDIM>", None),
            None
        );
    }

    #[test]
    fn a_sequence_marker_matches_the_frame_asked_for() {
        let tile = |name: &str, frame| tile_of(name, "t.<##>.", ".png", "<UDIM>", frame);
        assert_eq!(tile("t.00.1001.png", Some(0)), Some((0, 0)));
        assert_eq!(tile("t.0.1002.png", Some(0)), Some((1, 0)));
        assert_eq!(tile("t.02.1012.png", Some(0)), None);
        assert_eq!(tile("t.02.1012.png", Some(2)), Some((1, 1)));
        assert_eq!(tile("t.000.1001.png", Some(0)), None);
        // Without a frame the marker is text, as in MDL 1.4.
        assert_eq!(tile("t.00.1001.png", None), None);
        let after = |name: &str| tile_of(name, "t", ".<#>.png", "<UDIM>", Some(0));
        assert_eq!(after("t1001.0.png"), Some((0, 0)));
        assert_eq!(after("t1001.1.png"), None);
    }
}

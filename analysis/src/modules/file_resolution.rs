//! File resolution over the search paths (MDL 1.4 section 2.2).
//!
//! File paths here are MDL file paths, not file-system paths: `/a/x.mdl`
//! (absolute), `./x.mdl` or `../a/x.mdl` (strict relative) and `a/x.mdl`
//! (weak relative). A *canonical* path is absolute and names a file
//! relative to a search root.

/// What resolution needs to know of the files under the search paths.
pub trait FileListing {
    /// The number of search roots, in priority order.
    fn root_count(&self) -> usize;
    /// Whether the root holds a file at the canonical path (`/a/b/x.mdl`).
    fn contains(&self, root: usize, canonical: &str) -> bool;
}

/// The module whose file path is being resolved: its search root and its
/// directory as a canonical path with a trailing slash (`/a/b/`).
#[derive(Clone, Copy, Debug)]
pub struct CurrentModule<'a> {
    pub root: usize,
    pub directory: &'a str,
}

/// A successfully resolved file.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct ResolvedFile {
    pub root: usize,
    pub canonical: String,
}

/// Why a file path did not resolve.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum FileResolutionError {
    /// `.` not at the start or twice, `..` after other names, empty names.
    MalformedPath,
    /// More `..` than the current module has parent directories.
    AboveSearchRoot,
    /// A relative path where no current module gives it meaning.
    RelativeWithoutModule,
    /// No search root holds the canonical path.
    NotFound { canonical: String },
    /// Check 1: a strict relative path found a file in another search path
    /// than the current module's.
    ShadowedStrictRelative {
        canonical: String,
        found_root: usize,
    },
    /// Check 2: the current module's directory holds the file, but a
    /// search path of higher priority holds another one that wins.
    ShadowedInCurrentDirectory {
        canonical: String,
        found_root: usize,
    },
}

/// Resolves `path` as section 2.2 prescribes: normalization, translation
/// through the search roots in order, then Checks 1 and 2.
pub fn resolve_file_path(
    listing: &dyn FileListing,
    current: Option<CurrentModule>,
    path: &str,
) -> Result<ResolvedFile, FileResolutionError> {
    let names: Vec<&str> = path.trim_start_matches('/').split('/').collect();
    if names.iter().any(|name| name.is_empty()) {
        return Err(FileResolutionError::MalformedPath);
    }
    if path.starts_with('/') {
        if names.iter().any(|name| matches!(*name, "." | "..")) {
            return Err(FileResolutionError::MalformedPath);
        }
        let found = translate(listing, path)?;
        check_current_directory(listing, current, &found)?;
        return Ok(found);
    }
    let current = current.ok_or(FileResolutionError::RelativeWithoutModule)?;
    if matches!(names[0], "." | "..") {
        resolve_strict_relative(listing, current, &names)
    } else {
        if names.iter().any(|name| matches!(*name, "." | "..")) {
            return Err(FileResolutionError::MalformedPath);
        }
        let local = format!("{}{}", current.directory, path);
        let canonical = if listing.contains(current.root, &local) {
            local
        } else {
            format!("/{path}")
        };
        let found = translate(listing, &canonical)?;
        check_current_directory(listing, Some(current), &found)?;
        Ok(found)
    }
}

fn resolve_strict_relative(
    listing: &dyn FileListing,
    current: CurrentModule,
    names: &[&str],
) -> Result<ResolvedFile, FileResolutionError> {
    let mut directory: Vec<&str> = current
        .directory
        .split('/')
        .filter(|name| !name.is_empty())
        .collect();
    let mut rest = names;
    if rest[0] == "." {
        rest = &rest[1..];
    } else {
        while rest.first() == Some(&"..") {
            if directory.pop().is_none() {
                return Err(FileResolutionError::AboveSearchRoot);
            }
            rest = &rest[1..];
        }
    }
    if rest.is_empty() || rest.iter().any(|name| matches!(*name, "." | "..")) {
        return Err(FileResolutionError::MalformedPath);
    }
    let canonical = format!(
        "/{}",
        directory
            .iter()
            .chain(rest.iter())
            .copied()
            .collect::<Vec<_>>()
            .join("/")
    );
    if !listing.contains(current.root, &canonical) {
        return Err(FileResolutionError::NotFound { canonical });
    }
    let found = translate(listing, &canonical)?;
    if found.root != current.root {
        return Err(FileResolutionError::ShadowedStrictRelative {
            canonical,
            found_root: found.root,
        });
    }
    Ok(found)
}

fn translate(
    listing: &dyn FileListing,
    canonical: &str,
) -> Result<ResolvedFile, FileResolutionError> {
    (0..listing.root_count())
        .find(|&root| listing.contains(root, canonical))
        .map(|root| ResolvedFile {
            root,
            canonical: canonical.to_string(),
        })
        .ok_or_else(|| FileResolutionError::NotFound {
            canonical: canonical.to_string(),
        })
}

/// Check 2 of section 2.2.
fn check_current_directory(
    listing: &dyn FileListing,
    current: Option<CurrentModule>,
    found: &ResolvedFile,
) -> Result<(), FileResolutionError> {
    let Some(current) = current else {
        return Ok(());
    };
    let in_current_directory = found
        .canonical
        .strip_prefix(current.directory)
        .is_some_and(|rest| !rest.contains('/'));
    if in_current_directory
        && found.root != current.root
        && listing.contains(current.root, &found.canonical)
    {
        return Err(FileResolutionError::ShadowedInCurrentDirectory {
            canonical: found.canonical.clone(),
            found_root: found.root,
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Listing(Vec<Vec<&'static str>>);

    impl FileListing for Listing {
        fn root_count(&self) -> usize {
            self.0.len()
        }
        fn contains(&self, root: usize, canonical: &str) -> bool {
            self.0[root].contains(&canonical)
        }
    }

    /// The example file structure of section 2.2: two search paths, the
    /// current module `test.mdl` in `/a/b/` of the second.
    fn example() -> Listing {
        Listing(vec![
            vec!["/a/x.mdl", "/a/b/y.mdl", "/a/b/w.mdl"],
            vec!["/a/x.mdl", "/a/b/y.mdl", "/a/b/z.mdl", "/a/b/test.mdl"],
        ])
    }

    const CURRENT: CurrentModule = CurrentModule {
        root: 1,
        directory: "/a/b/",
    };

    fn resolve(path: &str) -> Result<ResolvedFile, FileResolutionError> {
        resolve_file_path(&example(), Some(CURRENT), path)
    }

    fn found(root: usize, canonical: &str) -> Result<ResolvedFile, FileResolutionError> {
        Ok(ResolvedFile {
            root,
            canonical: canonical.to_string(),
        })
    }

    #[test]
    fn the_example_table_of_section_2_2() {
        use FileResolutionError::*;
        let shadowed_locally = |root| {
            Err(ShadowedInCurrentDirectory {
                canonical: "/a/b/y.mdl".to_string(),
                found_root: root,
            })
        };
        assert_eq!(resolve("a/x.mdl"), found(0, "/a/x.mdl"), "file (1)");
        assert_eq!(resolve("/a/x.mdl"), found(0, "/a/x.mdl"), "file (1)");
        assert_eq!(
            resolve("./x.mdl"),
            Err(NotFound {
                canonical: "/a/b/x.mdl".to_string()
            })
        );
        assert_eq!(
            resolve("y.mdl"),
            shadowed_locally(0),
            "file (5) shadowed by (2)"
        );
        assert_eq!(
            resolve("a/b/y.mdl"),
            shadowed_locally(0),
            "file (5) shadowed by (2)"
        );
        assert_eq!(
            resolve("/a/b/y.mdl"),
            shadowed_locally(0),
            "file (5) shadowed by (2)"
        );
        assert_eq!(
            resolve("./y.mdl"),
            Err(ShadowedStrictRelative {
                canonical: "/a/b/y.mdl".to_string(),
                found_root: 0
            }),
            "file (5) shadowed by (2)"
        );
        assert_eq!(resolve("z.mdl"), found(1, "/a/b/z.mdl"), "file (6)");
        assert_eq!(resolve("a/b/z.mdl"), found(1, "/a/b/z.mdl"), "file (6)");
        assert_eq!(resolve("/a/b/z.mdl"), found(1, "/a/b/z.mdl"), "file (6)");
        assert_eq!(resolve("./z.mdl"), found(1, "/a/b/z.mdl"), "file (6)");
        assert_eq!(
            resolve("w.mdl"),
            Err(NotFound {
                canonical: "/w.mdl".to_string()
            }),
            "exists neither locally nor absolute"
        );
        assert_eq!(resolve("a/b/w.mdl"), found(0, "/a/b/w.mdl"), "file (3)");
        assert_eq!(resolve("/a/b/w.mdl"), found(0, "/a/b/w.mdl"), "file (3)");
        assert_eq!(
            resolve("./w.mdl"),
            Err(NotFound {
                canonical: "/a/b/w.mdl".to_string()
            }),
            "exists not locally"
        );
    }

    #[test]
    fn parent_directories_are_counted_against_the_module_path() {
        use FileResolutionError::*;
        assert_eq!(
            resolve("../x.mdl"),
            Err(ShadowedStrictRelative {
                canonical: "/a/x.mdl".to_string(),
                found_root: 0
            })
        );
        assert_eq!(resolve("../../a/b/z.mdl"), found(1, "/a/b/z.mdl"));
        assert_eq!(resolve("../../../x.mdl"), Err(AboveSearchRoot));
    }

    #[test]
    fn dots_are_only_allowed_at_the_start() {
        use FileResolutionError::*;
        assert_eq!(resolve("a/./x.mdl"), Err(MalformedPath));
        assert_eq!(resolve("./../x.mdl"), Err(MalformedPath));
        assert_eq!(resolve("/a/../x.mdl"), Err(MalformedPath));
        assert_eq!(resolve("a//x.mdl"), Err(MalformedPath));
        assert_eq!(resolve("./"), Err(MalformedPath));
    }

    #[test]
    fn relative_paths_need_a_current_module() {
        assert_eq!(
            resolve_file_path(&example(), None, "a/x.mdl"),
            Err(FileResolutionError::RelativeWithoutModule)
        );
        assert_eq!(
            resolve_file_path(&example(), None, "/a/b/z.mdl"),
            found(1, "/a/b/z.mdl")
        );
    }
}

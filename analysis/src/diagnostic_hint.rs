//! "Did you mean" hints for misspelled names.

/// The known name closest to `written`, if one is close enough to be a
/// likely misspelling: at most a third of its characters edited (and at
/// least one allowed).
pub fn closest<'a>(written: &str, known: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let budget = (written.chars().count() / 3).max(1);
    known
        .into_iter()
        .filter(|candidate| *candidate != written)
        .map(|candidate| (strsim::damerau_levenshtein(written, candidate), candidate))
        .filter(|(distance, _)| *distance <= budget)
        .min_by_key(|(distance, candidate)| (*distance, candidate.len()))
        .map(|(_, candidate)| candidate)
}

#[cfg(test)]
mod tests {
    use super::closest;

    #[test]
    fn suggests_near_names_only() {
        assert_eq!(
            closest("roughnes_u", ["roughness_u", "roughness_v", "tint"]),
            Some("roughness_u")
        );
        assert_eq!(closest("bas", ["base", "coat"]), Some("base"));
        assert_eq!(closest("xyz", ["base", "coat"]), None);
        assert_eq!(
            closest("tnit", ["tint"]),
            Some("tint"),
            "a transposition is one edit"
        );
    }
}

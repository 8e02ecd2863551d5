//! Semantic token deltas: the server keeps the last tokens it sent for each
//! document under a result id, and answers a delta request with the one
//! edit that turns those into the current tokens.

use tower_lsp_server::ls_types::*;

use super::State;

impl State {
    /// All the document's tokens, remembered under a new result id.
    pub fn full_semantic_tokens(&mut self, uri: &Uri) -> Option<SemanticTokens> {
        let file = self.file_of(uri)?;
        let mut tokens = self.semantic_tokens(uri, None)?;
        self.semantic_results_made += 1;
        let id = self.semantic_results_made.to_string();
        tokens.result_id = Some(id.clone());
        self.semantic_results
            .insert(file, (id, tokens.data.clone()));
        Some(tokens)
    }

    /// The edit from the tokens sent as `previous` to the current ones;
    /// all the tokens when `previous` is not the last result sent.
    pub fn semantic_tokens_delta(
        &mut self,
        uri: &Uri,
        previous: &str,
    ) -> Option<SemanticTokensFullDeltaResult> {
        let file = self.file_of(uri)?;
        let old = match self.semantic_results.get(&file) {
            Some((id, old)) if id == previous => old.clone(),
            _ => {
                return self
                    .full_semantic_tokens(uri)
                    .map(SemanticTokensFullDeltaResult::Tokens);
            }
        };
        let current = self.full_semantic_tokens(uri)?;
        Some(SemanticTokensFullDeltaResult::TokensDelta(
            SemanticTokensDelta {
                result_id: current.result_id,
                edits: token_edits(&old, &current.data),
            },
        ))
    }
}

/// At most one edit: what lies between the common start and the common end
/// of the two token lists. Offsets count `u32`s, five to a token.
pub(super) fn token_edits(old: &[SemanticToken], new: &[SemanticToken]) -> Vec<SemanticTokensEdit> {
    let same_start = old.iter().zip(new).take_while(|(a, b)| a == b).count();
    let same_end = old[same_start..]
        .iter()
        .rev()
        .zip(new[same_start..].iter().rev())
        .take_while(|(a, b)| a == b)
        .count();
    let removed = old.len() - same_start - same_end;
    let inserted = &new[same_start..new.len() - same_end];
    if removed == 0 && inserted.is_empty() {
        return Vec::new();
    }
    vec![SemanticTokensEdit {
        start: (same_start * 5) as u32,
        delete_count: (removed * 5) as u32,
        data: Some(inserted.to_vec()),
    }]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn token(delta_line: u32, length: u32) -> SemanticToken {
        SemanticToken {
            delta_line,
            delta_start: 0,
            length,
            token_type: 0,
            token_modifiers_bitset: 0,
        }
    }

    fn flat(tokens: &[SemanticToken]) -> Vec<u32> {
        tokens
            .iter()
            .flat_map(|t| {
                [
                    t.delta_line,
                    t.delta_start,
                    t.length,
                    t.token_type,
                    t.token_modifiers_bitset,
                ]
            })
            .collect()
    }

    /// Applies edits as a client does, on the flat `u32` array.
    fn apply(old: &[SemanticToken], edits: &[SemanticTokensEdit]) -> Vec<u32> {
        let mut data = flat(old);
        for edit in edits {
            let start = edit.start as usize;
            let inserted = flat(edit.data.as_deref().unwrap_or_default());
            data.splice(start..start + edit.delete_count as usize, inserted);
        }
        data
    }

    #[test]
    fn an_edit_turns_the_old_tokens_into_the_new() {
        let cases: Vec<(Vec<SemanticToken>, Vec<SemanticToken>)> = vec![
            (
                vec![token(0, 1), token(1, 2)],
                vec![token(0, 1), token(1, 2)],
            ),
            (
                vec![token(0, 1), token(1, 2)],
                vec![token(0, 1), token(2, 2), token(1, 2)],
            ),
            (
                vec![token(0, 1), token(1, 2), token(1, 3)],
                vec![token(0, 1), token(1, 3)],
            ),
            (vec![], vec![token(0, 4)]),
            (vec![token(0, 4)], vec![]),
            (
                vec![token(0, 1), token(0, 1)],
                vec![token(0, 1), token(0, 1), token(0, 1)],
            ),
        ];
        for (old, new) in cases {
            let edits = token_edits(&old, &new);
            assert!(edits.len() <= 1);
            assert_eq!(apply(&old, &edits), flat(&new), "{old:?} -> {new:?}");
        }
        assert!(token_edits(&[token(0, 1)], &[token(0, 1)]).is_empty());
    }
}

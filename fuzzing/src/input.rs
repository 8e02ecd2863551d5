//! What the targets make of their bytes, and the checks they share.

use std::ops::Range;

/// The input as text: MDL, JSON and the protocol are UTF-8, and bytes that
/// are not become U+FFFD, as an editor would show them.
pub fn text(data: &[u8]) -> String {
    String::from_utf8_lossy(data).into_owned()
}

/// Offsets to ask at: both ends of `text` and `count` places that the
/// input's bytes pick, each on a character boundary. The places are a
/// hash of the input, so a saved input asks at the same places again and
/// a mutation moves them.
pub fn offsets(data: &[u8], text: &str, count: u64) -> Vec<usize> {
    let mut offsets = vec![0, text.len()];
    for k in 0..count {
        let place = (fnv1a(data, k) % (text.len() as u64 + 1)) as usize;
        offsets.push(text.floor_char_boundary(place));
    }
    offsets.sort_unstable();
    offsets.dedup();
    offsets
}

/// The 64-bit FNV-1a hash of `data`, seeded with `seed`: stable across
/// Rust releases, unlike the standard library's hasher.
pub fn fnv1a(data: &[u8], seed: u64) -> u64 {
    let mut hash = 0xcbf2_9ce4_8422_2325u64 ^ seed.wrapping_mul(0x100_0000_01b3);
    for byte in data {
        hash ^= u64::from(*byte);
        hash = hash.wrapping_mul(0x100_0000_01b3);
    }
    hash
}

/// An answer's range of `text` lies inside it, on character boundaries:
/// the server turns it into positions, and an editor applies it.
pub fn assert_range(text: &str, range: &Range<usize>, what: &str) {
    assert!(
        range.start <= range.end && range.end <= text.len(),
        "{what}: the range {range:?} is not inside the text of {} bytes",
        text.len()
    );
    assert!(
        text.is_char_boundary(range.start) && text.is_char_boundary(range.end),
        "{what}: the range {range:?} splits a character"
    );
}

/// A scratch folder of this process for the files a target writes.
pub fn scratch_folder(name: &str) -> std::path::PathBuf {
    let folder = std::env::temp_dir().join(format!("mdl-fuzz-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&folder).expect("the scratch folder can be made");
    folder
}

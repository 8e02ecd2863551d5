//! Memory comes back when a file is forgotten: what the analysis computed
//! from a large module's text is dropped with it, not kept until some
//! query happens to run again. Live bytes are counted by this test's own
//! global allocator.

use std::alloc::{GlobalAlloc, Layout, System};
use std::collections::BTreeMap;
use std::sync::atomic::{AtomicIsize, Ordering};

use mdl_analysis::AnalysisHost;

struct Counting;

static LIVE: AtomicIsize = AtomicIsize::new(0);

// SAFETY: every call is passed on to the system allocator unchanged.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        LIVE.fetch_add(layout.size() as isize, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, pointer: *mut u8, layout: Layout) {
        LIVE.fetch_sub(layout.size() as isize, Ordering::Relaxed);
        unsafe { System.dealloc(pointer, layout) }
    }

    unsafe fn realloc(&self, pointer: *mut u8, layout: Layout, size: usize) -> *mut u8 {
        LIVE.fetch_add(size as isize - layout.size() as isize, Ordering::Relaxed);
        unsafe { System.realloc(pointer, layout, size) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

fn live() -> isize {
    LIVE.load(Ordering::Relaxed)
}

/// A module of `count` small functions.
fn large_module(count: usize) -> String {
    let mut text = String::from("mdl 1.4;\n");
    for i in 0..count {
        text.push_str(&format!(
            "export float f{i}(float x = 1.0) {{\n    float y = x * 2.0 + {i}.0;\n    return y > 0.5 ? y : -y;\n}}\n"
        ));
    }
    text
}

#[test]
fn a_forgotten_file_gives_back_what_its_analysis_held() {
    let mut host = AnalysisHost::new();
    // The standard modules and the queries' tables, before the file.
    let small = host.add_file("mdl 1.4;\nexport float g() { return 1.0; }\n".to_string());
    host.set_search_roots(vec![(
        "/".to_string(),
        BTreeMap::from([("/small.mdl".to_string(), small)]),
    )]);
    assert!(host.diagnostics(small).is_empty());
    let before = live();
    let file = host.add_file(large_module(3_000));
    host.set_search_roots(vec![(
        "/".to_string(),
        BTreeMap::from([
            ("/small.mdl".to_string(), small),
            ("/large.mdl".to_string(), file),
        ]),
    )]);
    assert!(host.diagnostics(file).is_empty());
    let analysed = live() - before;
    assert!(analysed > 10_000_000, "the analysis held {analysed} bytes");
    host.forget_file(file);
    host.set_search_roots(vec![(
        "/".to_string(),
        BTreeMap::from([("/small.mdl".to_string(), small)]),
    )]);
    let kept = live() - before;
    // The units' own results go with them (their trees, texts, items and
    // bodies). Salsa keeps the results of the queries that take a unit
    // and the workspace, which it stores under an interned pair that
    // outlives the unit: about half.
    assert!(
        kept * 10 < analysed * 6,
        "{kept} of the {analysed} bytes the analysis of the module held are kept after it is forgotten"
    );
}

//! The fixture format of the analysis tests (`tests/common/fixture.rs`):
//! files after `//- PATH` headers, `$0` for a cursor, and `^^^
//! severity[code]` marks under the lines they mark.

mod common;

use common::fixture::{Fixture, SeverityName, check_fixture};

#[test]
fn headers_roots_cursor_and_marks_are_read() {
    let fixture = Fixture::parse(
        "//- /a.mdl
mdl 1.4;
export float f(float class) { return $0class; }
//                   ^^^^^ error[reserved-word]
//- @1 /pkg/t.png
bytes
",
    );
    assert_eq!(fixture.files.len(), 2);
    assert_eq!(
        (fixture.files[0].0, fixture.files[0].1.as_str()),
        (0, "/a.mdl")
    );
    assert_eq!(
        (fixture.files[1].0, fixture.files[1].1.as_str()),
        (1, "/pkg/t.png")
    );
    assert_eq!(fixture.files[1].2, "bytes\n");
    let (file, at) = fixture.cursor.unwrap();
    assert_eq!(file, 0);
    assert!(fixture.files[0].2[at..].starts_with("class; }"));
    assert_eq!(fixture.marks.len(), 1);
    let mark = &fixture.marks[0];
    assert_eq!(&fixture.files[0].2[mark.range.clone()], "class");
    assert_eq!(mark.severity, SeverityName::Error);
    assert_eq!(mark.code, "reserved-word");
}

#[test]
fn a_text_without_headers_is_one_module() {
    let fixture = Fixture::parse("mdl 1.4;\n");
    assert_eq!(fixture.files.len(), 1);
    assert_eq!(fixture.files[0].1, "/m.mdl");
}

// Section 5.6 and 12.5, as fixtures.

#[test]
fn marks_match_the_diagnostics_section_5_6() {
    check_fixture(
        "mdl 1.4;
export float f(float catch, float lambda) { return lambda; }
//                   ^^^^^ error[reserved-word]
//                                ^^^^^^ warning[reserved-word-accepted]
//                                                 ^^^^^^ warning[reserved-word-accepted]
",
    );
}

#[test]
fn marks_across_modules_section_15_1() {
    check_fixture(
        "//- /main.mdl
mdl 1.4;
import ::lib::*;
export bool same() { return lib::A == lib::B; }
//                                 ^^ error[enum-comparison]
//- /lib.mdl
mdl 1.4;
export enum e1 { A };
export enum e2 { B };
",
    );
}

#[test]
#[should_panic(expected = "the diagnostics differ from the marks")]
fn a_missing_mark_fails() {
    check_fixture("mdl 1.4;\nexport float f(float catch) { return 1.0; }\n");
}

#[test]
#[should_panic(expected = "the diagnostics differ from the marks")]
fn a_mark_without_its_diagnostic_fails() {
    check_fixture(
        "mdl 1.4;
export float f(float x) { return x; }
//                   ^ error[reserved-word]
",
    );
}

#[test]
fn a_mark_of_the_first_columns_names_its_column() {
    let fixture = Fixture::parse(
        "mdl 1.4;
float g = 1.0;
//@0 ^^^^^^^^^^^^^^ error[global-variable]
",
    );
    assert_eq!(fixture.marks.len(), 1);
    assert_eq!(
        &fixture.files[0].2[fixture.marks[0].range.clone()],
        "float g = 1.0;"
    );
    assert_eq!(fixture.render(&fixture.marks), fixture.files[0].2);
    check_fixture(&fixture.files[0].2);
}

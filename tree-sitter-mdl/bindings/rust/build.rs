fn main() {
    let src_dir = std::path::Path::new("src");
    let parser_path = src_dir.join("parser.c");
    let scanner_path = src_dir.join("scanner.c");

    let mut build = cc::Build::new();
    build
        .std("c11")
        .include(src_dir)
        .file(&parser_path)
        .file(&scanner_path);
    // The generated parser has large static tables and intentionally unused
    // parameters; its warnings are not ours to fix.
    build.warnings(false);
    #[cfg(target_env = "msvc")]
    build.flag("-utf-8");
    build.compile("tree-sitter-mdl");

    println!("cargo:rerun-if-changed={}", parser_path.display());
    println!("cargo:rerun-if-changed={}", scanner_path.display());
}

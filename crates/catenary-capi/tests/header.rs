//! include/catenary.h is generated: it must be what cbindgen makes of src/lib.rs with
//! cbindgen.toml (`CATENARY_BLESS=1 cargo test -p catenary-capi --test header` rewrites it).

#[test]
fn the_header_is_what_cbindgen_makes_of_the_source() {
    let dir = env!("CARGO_MANIFEST_DIR");
    let config = cbindgen::Config::from_file(format!("{dir}/cbindgen.toml")).expect("cbindgen.toml");
    let bindings = cbindgen::Builder::new()
        .with_config(config)
        .with_src(format!("{dir}/src/lib.rs"))
        .generate()
        .expect("the API generates a header");
    let mut generated = Vec::new();
    bindings.write(&mut generated);
    let path = format!("{dir}/include/catenary.h");
    if std::env::var_os("CATENARY_BLESS").is_some() {
        std::fs::write(&path, &generated).expect("write the header");
    }
    let committed = std::fs::read(&path).unwrap_or_default();
    assert!(
        committed == generated,
        "include/catenary.h is not the generated header: run CATENARY_BLESS=1 cargo test -p catenary-capi --test header"
    );
}

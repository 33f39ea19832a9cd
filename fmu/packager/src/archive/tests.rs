use super::*;

#[test]
fn entry_names_follow_the_archive_rules() {
    let libraries: Vec<(Platform, Vec<u8>)> = Platform::ALL.map(|p| (p, b"lib".to_vec())).into();
    let documentation = ("<html/>", "MIT");
    for entry in fmu_entries(
        Standard::Fmi2,
        "AmbController",
        "<x/>",
        &libraries,
        documentation,
    ) {
        assert!(is_valid_entry_name(&entry.name), "{}", entry.name);
    }
    for bad in ["/abs", ".hidden", "a/.b", "a\\b", "a//b", ""] {
        assert!(!is_valid_entry_name(bad), "{bad}");
    }
}

#[test]
fn archive_round_trips_through_the_zip_reader() {
    let dir = std::env::temp_dir().join(format!("fmu-packager-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("t.fmu");
    let entries = fmu_entries(
        Standard::Fmi2,
        "RotorAuxBearing",
        "<fmiModelDescription/>",
        &[(Platform::Linux64, b"library bytes".to_vec())],
        ("<html></html>", ROTOR_LICENSE_TXT),
    );
    write_zip(&path, &entries).unwrap();
    let mut archive = zip::ZipArchive::new(std::fs::File::open(&path).unwrap()).unwrap();
    let names: Vec<String> = archive
        .file_names()
        .map(|n| n.unwrap().into_owned())
        .collect();
    assert_eq!(
        names,
        [
            "modelDescription.xml",
            "binaries/linux64/RotorAuxBearing.so",
            "documentation/index.html",
            "documentation/licenses/LICENSE.txt"
        ]
    );
    let mut so = archive
        .by_name("binaries/linux64/RotorAuxBearing.so")
        .unwrap();
    assert_eq!(so.compression(), CompressionMethod::Deflated);
    let mut bytes = Vec::new();
    std::io::Read::read_to_end(&mut so, &mut bytes).unwrap();
    assert_eq!(bytes, b"library bytes");
    drop(so);
    std::fs::remove_dir_all(&dir).unwrap();
}

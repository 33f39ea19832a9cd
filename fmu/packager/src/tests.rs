use super::*;
use binary::tests::*;

/// The generation time of the descriptions the tests render.
const STAMP: &str = "2024-01-02T03:04:05Z";

/// A temporary folder for one test's files, removed at the end.
struct Scratch(PathBuf);
impl Scratch {
    fn new(name: &str) -> Scratch {
        let dir = std::env::temp_dir().join(format!("package-fmu-{name}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        Scratch(dir)
    }
    fn file(&self, name: &str, contents: &[u8]) -> PathBuf {
        let path = self.0.join(name);
        std::fs::write(&path, contents).unwrap();
        path
    }
}
impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

type Zip = zip::ZipArchive<std::fs::File>;

/// The archive at `out`, asserted to hold, in this order, the description, `binaries`, the
/// documentation page and the license file `license`: an FMU's layout.
fn fmu_with_entries(out: &Path, binaries: &[&str], license: &str) -> Zip {
    let zip = zip::ZipArchive::new(std::fs::File::open(out).unwrap()).unwrap();
    let names: Vec<String> = zip.file_names().map(|n| n.unwrap().into_owned()).collect();
    let license = format!("documentation/licenses/{license}");
    let expected: Vec<&str> = [&["modelDescription.xml"], binaries]
        .concat()
        .into_iter()
        .chain(["documentation/index.html", &license])
        .collect();
    assert_eq!(names, expected);
    zip
}

/// The bytes of the entry `name`.
fn entry(zip: &mut Zip, name: &str) -> Vec<u8> {
    let mut bytes = Vec::new();
    std::io::Read::read_to_end(&mut zip.by_name(name).unwrap(), &mut bytes).unwrap();
    bytes
}

#[test]
fn libraries_of_three_platforms_land_in_their_folders() {
    let product = &product::AMB_CONTROLLER;
    let guid = product.guid.as_bytes();
    let scratch = Scratch::new("three");
    let all = all_functions();
    let binaries = vec![
        (
            Platform::Linux64,
            scratch.file("a.so", &elf(X86_64, ET_DYN, &all, guid)),
        ),
        (
            Platform::Win64,
            scratch.file("a.dll", &pe(PE_AMD64, PE_DLL, &all, guid)),
        ),
        (
            Platform::Darwin64,
            scratch.file("a.dylib", &macho(CPU_X86_64, MH_DYLIB, &all, guid)),
        ),
    ];
    let libraries = read_libraries(product, &binaries).unwrap();
    let entries = archive::fmu_entries(
        Standard::Fmi2,
        product.model_identifier(),
        &product.model_description_xml(STAMP),
        &libraries,
        ("<html/>", product.license_txt),
    );
    let out = scratch.0.join("out/AmbController.fmu");
    write_archive(&out, &entries).unwrap();
    let binaries_in_zip = [
        "binaries/linux64/AmbController.so",
        "binaries/win64/AmbController.dll",
        "binaries/darwin64/AmbController.dylib",
    ];
    let mut zip = fmu_with_entries(&out, &binaries_in_zip, "LICENSE.txt");
    let dll = entry(&mut zip, "binaries/win64/AmbController.dll");
    assert_eq!(dll, std::fs::read(&binaries[1].1).unwrap());
}

#[test]
fn a_refused_library_is_named_with_what_is_wrong() {
    let product = &product::ROTOR_AUX_BEARING;
    let guid = product.guid.as_bytes();
    let scratch = Scratch::new("refused");
    let so = scratch.file("librotor.so", &elf(X86_64, ET_DYN, &all_functions(), guid));
    let error = read_libraries(product, &[(Platform::Win64, so.clone())]).unwrap_err();
    assert_eq!(
        error,
        format!(
            "{} (win64): is not a PE x86-64 DLL (what win64 needs): it is an ELF 64-bit \
             X86_64 shared library",
            so.display()
        )
    );
    let dll = scratch.file("rotor.dll", &pe(PE_AMD64, PE_DLL, &without_do_step(), guid));
    let error = read_libraries(product, &[(Platform::Win64, dll.clone())]).unwrap_err();
    assert_eq!(
        error,
        format!(
            "{} (win64): does not export 1 of the 44 FMI 2.0 functions the FMU's \
             modelDescription.xml promises: fmi2DoStep",
            dll.display()
        )
    );
    // AmbController's library where RotorAuxBearing's is wanted: its GUID is missing.
    let other = product::AMB_CONTROLLER.guid.as_bytes();
    let dll = scratch.file("amb.dll", &pe(PE_AMD64, PE_DLL, &all_functions(), other));
    let error = read_libraries(product, &[(Platform::Win64, dll)]).unwrap_err();
    assert!(error.contains("does not contain the GUID"), "{error}");
}

#[test]
fn binary_arguments_name_a_known_platform_and_a_path() {
    assert_eq!(
        parse_binary("win64=x/RotorAuxBearing.dll").unwrap(),
        (Platform::Win64, PathBuf::from("x/RotorAuxBearing.dll"))
    );
    assert!(parse_binary("win32=a.dll")
        .unwrap_err()
        .contains("not one of linux64, win64, darwin64"));
    assert!(parse_binary("a.dll")
        .unwrap_err()
        .contains("expected <platform>=<library>"));
    assert!(parse_binary("darwin64=")
        .unwrap_err()
        .contains("no library path"));
}

/// FMI 3.0 archive (FMI 3.0 §2.5.1): binaries under the platform tuples, the licence at
/// documentation/licenses/license.txt, the FMI 3.0 description; libraries that export only
/// the FMI 2.0 functions are refused, naming what is missing.
#[test]
fn the_fmi3_archive_has_the_fmi3_layout_and_wants_the_fmi3_functions() {
    let product = &product::ROTOR_AUX_BEARING;
    let guid = product.guid.as_bytes();
    let scratch = Scratch::new("fmi3");
    let xml = product.model_description_fmi3_xml(STAMP);
    let mut both = all_functions();
    both.extend(binary::promised_functions_fmi3(&xml));
    let binaries = vec![
        (
            Platform::Linux64,
            scratch.file("a.so", &elf(X86_64, ET_DYN, &both, guid)),
        ),
        (
            Platform::Win64,
            scratch.file("a.dll", &pe(PE_AMD64, PE_DLL, &both, guid)),
        ),
    ];
    let out = scratch.0.join("out/fmi3/RotorAuxBearing.fmu");
    write_fmi3_archive(product, &binaries, None, &out, STAMP).unwrap();
    let binaries_in_zip = [
        "binaries/x86_64-linux/RotorAuxBearing.so",
        "binaries/x86_64-windows/RotorAuxBearing.dll",
    ];
    let mut zip = fmu_with_entries(&out, &binaries_in_zip, "license.txt");
    let text = String::from_utf8(entry(&mut zip, "modelDescription.xml")).unwrap();
    assert_eq!(text, xml);
    assert!(text.contains("fmiVersion=\"3.0\""));
    let html = String::from_utf8(entry(&mut zip, "documentation/index.html")).unwrap();
    assert!(html.contains("FMI 3.0 FMU"), "the page says which standard");

    // the FMI 2.0-only library of today: 75 - 1 (fmi3ActivateModelPartition is Scheduled
    // Execution, which the description does not declare) = 74 functions missing
    let fmi2_only = scratch.file("b.so", &elf(X86_64, ET_DYN, &all_functions(), guid));
    let error = write_fmi3_archive(
        product,
        &[(Platform::Linux64, fmi2_only)],
        None,
        &scratch.0.join("b.fmu"),
        STAMP,
    )
    .unwrap_err();
    assert!(
        error.contains("does not export 74 of the 74 FMI 3.0 functions"),
        "{error}"
    );
    assert!(error.contains("fmi3DoStep") && error.contains("fmi3GetEventIndicators"));
}

/// The FMI 3.0 description of each FMU: its token is the FMI 2.0 GUID the library checks,
/// every table row is declared with the element of its type and its value reference, the
/// rotor's event indicators are all named (contract in model_description::fmi3).
#[test]
fn the_fmi3_descriptions_declare_every_row_and_the_fmi2_guid() {
    use model_description::fmi3;
    for product in product::ALL {
        let xml = product.model_description_fmi3_xml(STAMP);
        product.interface.check().unwrap();
        assert!(
            xml.contains(&format!("instantiationToken=\"{}\"", product.guid)),
            "{}",
            product.model_identifier()
        );
        for v in product.interface.variables {
            let element = fmi3::access_type(v.base_type).element();
            let declared = format!(
                "<{element} name=\"{}\" valueReference=\"{}\"",
                v.name, v.value_reference
            );
            assert_eq!(xml.matches(&declared).count(), 1, "{declared}");
        }
        assert!(xml.contains(
            "<Float64 name=\"time\" valueReference=\"0\" description=\"Simulation time\" \
             causality=\"independent\" variability=\"continuous\""
        ));
        let indicators = xml.matches("<EventIndicator valueReference=").count();
        let expected = if product.interface.info.model_exchange.is_some() {
            product.interface.info.event_indicators.len()
        } else {
            0
        };
        assert_eq!(indicators, expected, "{}", product.model_identifier());
        // the same generation time as the FMI 2.0 description
        let stamp = |x: &str| x.split("generationDateAndTime=\"").nth(1).unwrap()[..20].to_string();
        assert_eq!(stamp(&xml), stamp(&product.model_description_xml(STAMP)));
    }
}

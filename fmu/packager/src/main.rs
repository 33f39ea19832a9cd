//! `package-fmu`: builds an FMU of the project (RotorAuxBearing.fmu, AmbController.fmu) from
//! its release shared library, and from libraries of other platforms built elsewhere.
//!
//! Usage: package-fmu --lib target/release/librotor_aux_bearing_fmu.so --out out/RotorAuxBearing.fmu
//!                    [--binary win64=rotor_aux_bearing_fmu.dll] [--binary darwin64=librotor_aux_bearing_fmu.dylib]
//!                    [--plot-csv default-run.csv] [--model RotorAuxBearing|AmbController]
//!                    [--out3 out/fmi3/RotorAuxBearing.fmu]
//!
//! `--out3` also writes the FMI 3.0 archive of the same libraries (docs/fmi3.md): its FMI 3.0
//! modelDescription.xml, `binaries/<platform tuple>/`, documentation and
//! `documentation/licenses/license.txt`; the libraries must then export the fmi3* functions too.

mod archive;
mod binary;
mod documentation;
#[cfg(test)]
mod interface_doc;
mod plot;
mod product;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use binary::Platform;
use documentation::Standard;

const USAGE: &str = "usage: package-fmu --lib <librotor_aux_bearing_fmu.so> --out <RotorAuxBearing.fmu> [--binary <platform>=<library>]... [--plot-csv <default-run.csv>] [--model RotorAuxBearing|AmbController] [--out3 <fmi3/RotorAuxBearing.fmu>]\n       (--model defaults to RotorAuxBearing; <platform> is linux64, win64 or darwin64, and --binary linux64= replaces --lib)";

struct Args {
    /// One library per platform, in `Platform` order.
    binaries: Vec<(Platform, PathBuf)>,
    out: PathBuf,
    /// The FMI 3.0 archive to write besides the FMI 2.0 one.
    out3: Option<PathBuf>,
    plot_csv: Option<PathBuf>,
    product: &'static product::Product,
}

/// `win64=path/RotorAuxBearing.dll` of `--binary`.
fn parse_binary(value: &str) -> Result<(Platform, PathBuf), String> {
    let (folder, path) = value
        .split_once('=')
        .ok_or_else(|| format!("--binary {value}: expected <platform>=<library>\n{USAGE}"))?;
    let platform = Platform::from_folder(folder).ok_or_else(|| {
        let known: Vec<&str> = Platform::ALL.iter().map(|p| p.folder()).collect();
        format!(
            "--binary {value}: the platform {folder:?} is not one of {}",
            known.join(", ")
        )
    })?;
    if path.is_empty() {
        return Err(format!("--binary {value}: no library path after '='"));
    }
    Ok((platform, PathBuf::from(path)))
}

fn parse_args() -> Result<Args, String> {
    let mut lib = None;
    let mut out = None;
    let mut out3 = None;
    let mut plot_csv = None;
    let mut binaries: Vec<(Platform, PathBuf)> = Vec::new();
    let mut product = &product::ROTOR_AUX_BEARING;
    let mut args = std::env::args_os().skip(1);
    while let Some(flag) = args.next() {
        let flag = flag.to_string_lossy().into_owned();
        if flag == "-h" || flag == "--help" {
            return Err(USAGE.to_string());
        }
        let value = args
            .next()
            .map(PathBuf::from)
            .ok_or_else(|| format!("{flag} needs a value\n{USAGE}"))?;
        match flag.as_str() {
            "--lib" => lib = Some(value),
            "--out" => out = Some(value),
            "--out3" => out3 = Some(value),
            "--plot-csv" => plot_csv = Some(value),
            "--binary" => {
                let (platform, path) = parse_binary(&value.to_string_lossy())?;
                if binaries.iter().any(|(p, _)| *p == platform) {
                    return Err(format!("--binary {}= given twice", platform.folder()));
                }
                binaries.push((platform, path));
            }
            "--model" => {
                let name = value.to_string_lossy();
                product = product::by_identifier(&name).ok_or_else(|| {
                    let known: Vec<&str> =
                        product::ALL.iter().map(|p| p.model_identifier()).collect();
                    format!("--model {name}: not one of {}\n{USAGE}", known.join(", "))
                })?;
            }
            _ => return Err(format!("unknown argument {flag}\n{USAGE}")),
        }
    }
    // --lib is the linux64 library unless --binary linux64= names another.
    if let Some(lib) = lib {
        if !binaries.iter().any(|(p, _)| *p == Platform::Linux64) {
            binaries.push((Platform::Linux64, lib));
        }
    }
    if binaries.is_empty() {
        return Err(format!(
            "no shared library: give --lib or --binary <platform>=<library>\n{USAGE}"
        ));
    }
    binaries.sort_by_key(|(p, _)| *p);
    Ok(Args {
        binaries,
        out: out.ok_or_else(|| format!("--out is required\n{USAGE}"))?,
        out3,
        plot_csv,
        product,
    })
}

/// Reads each library and checks that it is `product`'s (its GUID) and a shared library of
/// its platform exporting every function modelDescription.xml promises. An error names the
/// file and says what is wrong with it.
fn read_libraries(
    product: &product::Product,
    binaries: &[(Platform, PathBuf)],
) -> Result<Vec<(Platform, Vec<u8>)>, String> {
    let xml = product.model_description_xml(&model_description::generation_date_and_time());
    let functions = binary::promised_functions(&xml);
    read_libraries_exporting(product, binaries, &functions)
}

/// [`read_libraries`], checking that each exports `functions`.
fn read_libraries_exporting(
    product: &product::Product,
    binaries: &[(Platform, PathBuf)],
    functions: &[&str],
) -> Result<Vec<(Platform, Vec<u8>)>, String> {
    let mut libraries = Vec::new();
    for (platform, path) in binaries {
        let refused = |what: String| format!("{} ({}): {what}", path.display(), platform.folder());
        let library = std::fs::read(path)
            .map_err(|e| refused(format!("cannot read the shared library: {e}")))?;
        binary::check_library(*platform, &library, functions).map_err(refused)?;
        // fmi2Instantiate compares against the GUID compiled into the library: a library
        // without it is another FMU's (the library and --model do not match).
        if !contains(&library, product.guid.as_bytes()) {
            return Err(refused(format!(
                "does not contain the GUID {} of {}: it is not that FMU's library",
                product.guid,
                product.model_identifier()
            )));
        }
        libraries.push((*platform, library));
    }
    Ok(libraries)
}

fn run() -> Result<(), String> {
    let args = parse_args()?;
    let product = args.product;
    let libraries = read_libraries(product, &args.binaries)?;
    // One stamp for both descriptions (SOURCE_DATE_EPOCH if set).
    let generated = model_description::generation_date_and_time();
    let xml = product.model_description_xml(&generated);

    let plot = match &args.plot_csv {
        None => {
            let series = (product.default_run)(&product.interface.info, product.plot_outputs)?;
            Some(plot::svg(&series))
        }
        Some(path) => {
            let text = std::fs::read_to_string(path)
                .map_err(|e| format!("cannot read the plot CSV {}: {e}", path.display()))?;
            let series =
                plot::Series::from_csv(&text).map_err(|e| format!("{}: {e}", path.display()))?;
            Some(plot::svg(&series))
        }
    };
    write_package(
        product,
        Standard::Fmi2,
        &xml,
        &libraries,
        plot.as_deref(),
        &args.out,
        "",
    )?;
    println!("  GUID {}", product.guid);
    if args.plot_csv.is_none() {
        println!("  documentation plot: the default experiment, simulated by the packager with the model's own code");
    }
    if let Some(out3) = &args.out3 {
        write_fmi3_archive(product, &args.binaries, plot.as_deref(), out3, &generated)?;
    }
    Ok(())
}

/// The FMI 3.0 archive of the same libraries, which must export every fmi3* function of the
/// interface types the FMI 3.0 description declares; its description stamped `generated`, as
/// the FMI 2.0 one.
fn write_fmi3_archive(
    product: &product::Product,
    binaries: &[(Platform, PathBuf)],
    plot: Option<&str>,
    out: &Path,
    generated: &str,
) -> Result<(), String> {
    let xml = product.model_description_fmi3_xml(generated);
    let functions = binary::promised_functions_fmi3(&xml);
    let libraries = read_libraries_exporting(product, binaries, &functions)?;
    write_package(
        product,
        Standard::Fmi3,
        &xml,
        &libraries,
        plot,
        out,
        " (FMI 3.0)",
    )?;
    println!("  instantiationToken {}", product.guid);
    Ok(())
}

/// Writes the archive of one standard (description, libraries, documentation with `plot`,
/// license) to `out` and lists its entries; `label` follows the path in the first line.
fn write_package(
    product: &product::Product,
    standard: Standard,
    xml: &str,
    libraries: &[(Platform, Vec<u8>)],
    plot: Option<&str>,
    out: &Path,
    label: &str,
) -> Result<(), String> {
    let html = documentation::index_html(product, plot, standard);
    let entries = archive::fmu_entries(
        standard,
        product.model_identifier(),
        xml,
        libraries,
        (&html, product.license_txt),
    );
    write_archive(out, &entries)?;
    println!("package-fmu: wrote {}{label}", out.display());
    for entry in &entries {
        println!("  {:>9} bytes  {}", entry.contents.len(), entry.name);
    }
    Ok(())
}

fn write_archive(out: &Path, entries: &[archive::Entry]) -> Result<(), String> {
    if let Some(dir) = out.parent() {
        if !dir.as_os_str().is_empty() {
            std::fs::create_dir_all(dir)
                .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
        }
    }
    archive::write_zip(out, entries)
}

fn contains(haystack: &[u8], needle: &[u8]) -> bool {
    haystack.windows(needle.len()).any(|w| w == needle)
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("package-fmu: {message}");
            ExitCode::FAILURE
        }
    }
}

#[cfg(test)]
mod tests;

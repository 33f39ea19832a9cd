//! `package-fmu`: builds an FMU of the project (RotorAuxBearing.fmu, AmbController.fmu) from
//! its release shared library.
//!
//! Usage: package-fmu --lib target/release/librotor_aux_bearing_fmu.so --out out/RotorAuxBearing.fmu
//!                    [--plot-csv default-run.csv] [--model RotorAuxBearing|AmbController]

mod archive;
mod documentation;
#[cfg(test)]
mod interface_doc;
mod plot;
mod product;

use std::path::PathBuf;
use std::process::ExitCode;

const USAGE: &str = "usage: package-fmu --lib <librotor_aux_bearing_fmu.so> --out <RotorAuxBearing.fmu> [--plot-csv <default-run.csv>] [--model RotorAuxBearing|AmbController]\n       (--model defaults to RotorAuxBearing)";

struct Args {
    lib: PathBuf,
    out: PathBuf,
    plot_csv: Option<PathBuf>,
    product: &'static product::Product,
}

fn parse_args() -> Result<Args, String> {
    let mut lib = None;
    let mut out = None;
    let mut plot_csv = None;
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
            "--plot-csv" => plot_csv = Some(value),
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
    Ok(Args {
        lib: lib.ok_or_else(|| format!("--lib is required\n{USAGE}"))?,
        out: out.ok_or_else(|| format!("--out is required\n{USAGE}"))?,
        plot_csv,
        product,
    })
}

fn run() -> Result<(), String> {
    let args = parse_args()?;
    let product = args.product;
    let library = std::fs::read(&args.lib)
        .map_err(|e| format!("cannot read the shared library {}: {e}", args.lib.display()))?;
    // fmi2Instantiate compares against the GUID compiled into the library: a library without
    // it is another FMU's (--lib and --model do not match).
    if !contains(&library, product.guid.as_bytes()) {
        return Err(format!(
            "{} does not contain the GUID {} of {}: it is not that FMU's library",
            args.lib.display(),
            product.guid,
            product.model_identifier()
        ));
    }

    let plot = match &args.plot_csv {
        None => {
            let series = (product.default_run)(&product.info, product.plot_outputs)?;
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
    let html = documentation::index_html(product, plot.as_deref());

    let entries = archive::fmu_entries(
        product.model_identifier(),
        product.model_description_xml,
        &library,
        &html,
        product.license_txt,
    );
    if let Some(dir) = args.out.parent() {
        if !dir.as_os_str().is_empty() {
            std::fs::create_dir_all(dir)
                .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
        }
    }
    archive::write_zip(&args.out, &entries)?;

    println!("package-fmu: wrote {}", args.out.display());
    for entry in &entries {
        println!("  {:>9} bytes  {}", entry.contents.len(), entry.name);
    }
    println!("  GUID {}", product.guid);
    if args.plot_csv.is_none() {
        println!("  documentation plot: the default experiment, simulated by the packager with the model's own code");
    }
    Ok(())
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

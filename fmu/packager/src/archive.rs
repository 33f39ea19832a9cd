//! The .fmu archive: its entries and the zip writer.

use std::io::Write;
use std::path::Path;

use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

use crate::binary::Platform;
use crate::documentation::Standard;

/// One file of the archive; `name` uses forward slashes and is relative.
pub struct Entry {
    pub name: String,
    pub contents: Vec<u8>,
    /// Unix permissions (the shared library is executable).
    pub mode: u32,
}

/// The licence text of an FMU: its title (underlined by `$rule`), the terms, what the model is
/// not (`$caveat`, after "The ") and the crates its library links statically (`$linked`).
macro_rules! license_txt {
    ($title:literal, $rule:literal, $caveat:literal, $linked:literal) => {
        concat!(
            $title,
            "\n",
            $rule,
            "\n\nSPDX-License-Identifier: MIT OR Apache-2.0\n\n\
This FMU (its model description, shared library and documentation) is part of the
RotorAuxBearing project. You may use, copy, modify and distribute it under the terms of
either of these licences, at your option:

  - the MIT licence (SPDX identifier MIT), or
  - the Apache License, Version 2.0 (SPDX identifier Apache-2.0).

The full texts of both licences are published by the SPDX project under those identifiers.

The software is provided \"as is\", without warranty of any kind, express or implied. The\n",
            $caveat,
            "\n\nThe shared library statically links Rust crates published under MIT and/or Apache-2.0
licences (among them ",
            $linked,
            "); their licences apply to those parts.\n"
        )
    };
}

/// documentation/licenses/LICENSE.txt of RotorAuxBearing.fmu.
pub const ROTOR_LICENSE_TXT: &str = license_txt!(
    "RotorAuxBearing FMU",
    "===================",
    "model is a planar rigid-rotor idealisation of an AMB-supported rotor touching its auxiliary
bearing; check its assumptions (documentation/index.html) before relying on its results.",
    "nalgebra, libc, fmi-sys, quick-xml"
);

/// documentation/licenses/LICENSE.txt of AmbController.fmu.
pub const CONTROLLER_LICENSE_TXT: &str = license_txt!(
    "AmbController FMU",
    "=================",
    "controller is a textbook PID law acting on a pure force input; it does not model the
current-to-force nonlinearity or the negative stiffness of a real magnetic bearing.",
    "libc and quick-xml"
);

/// documentation/licenses/LICENSE.txt of RotorTwoBearings.fmu.
pub const TWO_PLANES_LICENSE_TXT: &str = license_txt!(
    "RotorTwoBearings FMU",
    "====================",
    "model is a rigid-rotor idealisation (small tilts, fixed auxiliary-bearing mounts and races,
regularised friction, prescribed spin); check its assumptions (documentation/index.html)
before relying on its results.",
    "nalgebra, libc, fmi-sys, quick-xml"
);

/// The entries of `<model_identifier>.fmu` of `standard`, in archive order: its
/// modelDescription.xml, one shared library per platform in the order of `libraries`,
/// documentation/index.html and the licence.
/// - FMI 2.0: the libraries at `binaries/<platform>/<model_identifier>.<so|dll|dylib>`, the
///   licence at `documentation/licenses/LICENSE.txt`;
/// - FMI 3.0 (§2.5.1, "Structure of the ZIP file"): the same libraries (they export the fmi3*
///   functions too) at `binaries/<platform tuple>/<model_identifier>.<so|dll|dylib>`, the
///   licence at `documentation/licenses/license.txt`, the entry point FMI 3.0 names.
pub fn fmu_entries(
    standard: Standard,
    model_identifier: &str,
    model_description_xml: &str,
    libraries: &[(Platform, Vec<u8>)],
    documentation: (&str, &str),
) -> Vec<Entry> {
    let (index_html, license_txt) = documentation;
    let library_name = |platform: Platform| match standard {
        Standard::Fmi2 => library_entry_name(platform, model_identifier),
        Standard::Fmi3 => {
            let (tuple, extension) = (platform.tuple(), platform.extension());
            format!("binaries/{tuple}/{model_identifier}.{extension}")
        }
    };
    let license_name = match standard {
        Standard::Fmi2 => "documentation/licenses/LICENSE.txt",
        Standard::Fmi3 => "documentation/licenses/license.txt",
    };
    let documents = Documents {
        index_html,
        license_txt,
        license_name,
    };
    entries(model_description_xml, libraries, library_name, documents)
}

/// The documentation entries of an archive.
struct Documents<'a> {
    index_html: &'a str,
    license_txt: &'a str,
    /// Where the licence goes (FMI 2.0 and FMI 3.0 spell it differently).
    license_name: &'a str,
}

/// The description, the libraries (named by `library_name`) and the documentation, in
/// archive order: the layout both versions share.
fn entries(
    model_description_xml: &str,
    libraries: &[(Platform, Vec<u8>)],
    library_name: impl Fn(Platform) -> String,
    documents: Documents,
) -> Vec<Entry> {
    let file = |name: &str, contents: &str| Entry {
        name: name.to_string(),
        contents: contents.as_bytes().to_vec(),
        mode: 0o644,
    };
    let mut entries = vec![file("modelDescription.xml", model_description_xml)];
    entries.extend(libraries.iter().map(|(platform, library)| Entry {
        name: library_name(*platform),
        contents: library.clone(),
        mode: 0o755,
    }));
    entries.push(file("documentation/index.html", documents.index_html));
    entries.push(file(documents.license_name, documents.license_txt));
    entries
}

/// `binaries/win64/RotorAuxBearing.dll` and the like (FMI 2.0.4 section 2.1).
pub fn library_entry_name(platform: Platform, model_identifier: &str) -> String {
    format!(
        "binaries/{}/{model_identifier}.{}",
        platform.folder(),
        platform.extension()
    )
}

/// An archive entry name as docs/fmi-conformance.md requires: relative, forward slashes, no part starting
/// with '.', no empty parts.
pub fn is_valid_entry_name(name: &str) -> bool {
    !name.is_empty()
        && !name.contains('\\')
        && name
            .split('/')
            .all(|part| !part.is_empty() && !part.starts_with('.'))
}

/// Writes the entries, deflated, with a fixed timestamp so that equal inputs give equal bytes.
pub fn write_zip(path: &Path, entries: &[Entry]) -> Result<(), String> {
    let failed = |e: &dyn std::fmt::Display| format!("cannot write {}: {e}", path.display());
    let file = std::fs::File::create(path).map_err(|e| failed(&e))?;
    let mut zip = ZipWriter::new(file);
    for entry in entries {
        if !is_valid_entry_name(&entry.name) {
            return Err(format!("illegal archive entry name {:?}", entry.name));
        }
        let options = SimpleFileOptions::default()
            .compression_method(CompressionMethod::Deflated)
            .last_modified_time(DateTime::default())
            .unix_permissions(entry.mode);
        zip.start_file(entry.name.as_str(), options)
            .map_err(|e| failed(&e))?;
        zip.write_all(&entry.contents).map_err(|e| failed(&e))?;
    }
    zip.finish().map_err(|e| failed(&e))?;
    Ok(())
}

#[cfg(test)]
mod tests;

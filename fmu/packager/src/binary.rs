//! The shared libraries of an archive, one per platform: which platform a file is built for and
//! whether it exports every FMI 2.0 function its modelDescription.xml promises.
//!
//! Platforms (FMI 2.0.4 section 2.1, "binaries/<platform>"):
//! - `linux64`: an ELF 64-bit x86-64 shared object (`ET_DYN`), its dynamic symbol table;
//! - `win64`: a PE32+ x86-64 DLL (`IMAGE_FILE_DLL`), its export directory;
//! - `darwin64`: a 64-bit x86-64 Mach-O dylib (`MH_DYLIB`), its export trie (or, without one,
//!   its external symbols); names there carry a leading underscore. FMI 2.0's darwin64 is
//!   x86-64 macOS, so an arm64-only dylib is refused; a universal (fat) file is accepted when it
//!   has an x86-64 slice, and that slice is the one checked (an arm64 slice rides along unused).
//!
//! A library is only read, never loaded: the check runs on any host.

use object::macho::{FatArch32, FatArch64};
use object::read::macho::{FatArch, MachOFatFile};
use object::{Architecture, BinaryFormat, FileKind, NameOrOrdinal, Object, ObjectKind};

/// A folder of `binaries/` that this packager fills.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Platform {
    Linux64,
    Win64,
    Darwin64,
}

impl Platform {
    pub const ALL: [Platform; 3] = [Platform::Linux64, Platform::Win64, Platform::Darwin64];

    /// The folder under `binaries/`, as `--binary` names it.
    pub fn folder(self) -> &'static str {
        match self {
            Platform::Linux64 => "linux64",
            Platform::Win64 => "win64",
            Platform::Darwin64 => "darwin64",
        }
    }

    /// The folder under `binaries/` of an FMI 3.0 archive: the platform tuple of FMI 3.0 §2.5.1
    /// ("Platform Tuple Definition", `<arch>-<sys>`) that names the same platform.
    pub fn tuple(self) -> &'static str {
        match self {
            Platform::Linux64 => "x86_64-linux",
            Platform::Win64 => "x86_64-windows",
            Platform::Darwin64 => "x86_64-darwin",
        }
    }

    /// The extension of `<modelIdentifier>.<ext>` (FMI 2.0.4 section 2.1).
    pub fn extension(self) -> &'static str {
        match self {
            Platform::Linux64 => "so",
            Platform::Win64 => "dll",
            Platform::Darwin64 => "dylib",
        }
    }

    pub fn from_folder(folder: &str) -> Option<Platform> {
        Platform::ALL.into_iter().find(|p| p.folder() == folder)
    }

    /// What a file for this platform has to be, for the messages.
    fn wanted(self) -> &'static str {
        match self {
            Platform::Linux64 => "an ELF x86-64 shared object",
            Platform::Win64 => "a PE x86-64 DLL",
            Platform::Darwin64 => "a Mach-O x86-64 dylib",
        }
    }

    fn format(self) -> BinaryFormat {
        match self {
            Platform::Linux64 => BinaryFormat::Elf,
            Platform::Win64 => BinaryFormat::Pe,
            Platform::Darwin64 => BinaryFormat::MachO,
        }
    }

    /// The prefix the platform's C compilers put before a C function's name (Mach-O: `_`).
    fn symbol_prefix(self) -> &'static str {
        match self {
            Platform::Darwin64 => "_",
            Platform::Linux64 | Platform::Win64 => "",
        }
    }
}

/// The functions every FMI 2.0 FMU exports (FMI 2.0.4 section 2.1.x, "common functions").
pub const COMMON_FUNCTIONS: &[&str] = &[
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
];

/// The Co-Simulation functions (FMI 2.0.4 section 4.2).
pub const CO_SIMULATION_FUNCTIONS: &[&str] = &[
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

/// The Model Exchange functions (FMI 2.0.4 section 3.2).
pub const MODEL_EXCHANGE_FUNCTIONS: &[&str] = &[
    "fmi2EnterEventMode",
    "fmi2NewDiscreteStates",
    "fmi2EnterContinuousTimeMode",
    "fmi2CompletedIntegratorStep",
    "fmi2SetTime",
    "fmi2SetContinuousStates",
    "fmi2GetDerivatives",
    "fmi2GetEventIndicators",
    "fmi2GetContinuousStates",
    "fmi2GetNominalsOfContinuousStates",
];

/// The functions a library of the FMU described by `model_description_xml` must export: the
/// common ones, plus those of each interface type the description declares (an FMU exports
/// all functions of its interface types, supported capabilities or not: FMI 2.0.4 section 2.1).
pub fn promised_functions(model_description_xml: &str) -> Vec<&'static str> {
    let mut functions = COMMON_FUNCTIONS.to_vec();
    if model_description_xml.contains("<CoSimulation") {
        functions.extend_from_slice(CO_SIMULATION_FUNCTIONS);
    }
    if model_description_xml.contains("<ModelExchange") {
        functions.extend_from_slice(MODEL_EXCHANGE_FUNCTIONS);
    }
    functions
}

/// The functions a library of the FMU whose FMI 3.0 description is `model_description_xml`
/// must export: the common ones and those of each interface type it declares
/// ([`model_description::fmi3`]'s lists of `fmi3Functions.h`).
pub fn promised_functions_fmi3(model_description_xml: &str) -> Vec<&'static str> {
    use model_description::fmi3;
    let mut functions = fmi3::COMMON_FUNCTIONS.to_vec();
    if model_description_xml.contains("<ModelExchange") {
        functions.extend_from_slice(fmi3::MODEL_EXCHANGE_FUNCTIONS);
    }
    if model_description_xml.contains("<CoSimulation") {
        functions.extend_from_slice(fmi3::CO_SIMULATION_FUNCTIONS);
    }
    functions
}

/// Checks that `data` is a shared library of `platform` that exports every one of `functions`
/// (FMI 2.0 or FMI 3.0 ones: the message names the standard of the first).
/// The error says what is wrong; the caller names the file.
pub fn check_library(platform: Platform, data: &[u8], functions: &[&str]) -> Result<(), String> {
    let image = platform_image(platform, data)?;
    let file = object::File::parse(image).map_err(|e| {
        format!(
            "is not {} (what {} needs): {e}",
            platform.wanted(),
            platform.folder()
        )
    })?;
    let is_wanted = file.format() == platform.format()
        && file.architecture() == Architecture::X86_64
        && file.is_64()
        && file.kind() == ObjectKind::Dynamic;
    if !is_wanted {
        return Err(format!(
            "is not {} (what {} needs): it is {}",
            platform.wanted(),
            platform.folder(),
            describe(&file)
        ));
    }
    let exports = file
        .exports()
        .map_err(|e| format!("has an unreadable export table: {e}"))?;
    let mut names = Vec::new();
    for export in exports {
        let export = export.map_err(|e| format!("has an unreadable export table: {e}"))?;
        if let NameOrOrdinal::Name(name) = export.name() {
            names.push(name.to_vec());
        }
    }
    let missing: Vec<&str> = functions
        .iter()
        .copied()
        .filter(|f| {
            let symbol = format!("{}{f}", platform.symbol_prefix());
            !names.iter().any(|n| n == symbol.as_bytes())
        })
        .collect();
    if !missing.is_empty() {
        return Err(format!(
            "does not export {} of the {} {} functions the FMU's modelDescription.xml \
             promises: {}",
            missing.len(),
            functions.len(),
            if functions.first().is_some_and(|f| f.starts_with("fmi3")) {
                "FMI 3.0"
            } else {
                "FMI 2.0"
            },
            missing.join(", ")
        ));
    }
    Ok(())
}

/// The bytes to check: the file itself, or for darwin64 the x86-64 slice of a universal file.
fn platform_image(platform: Platform, data: &[u8]) -> Result<&[u8], String> {
    let kind = FileKind::parse(data).map_err(|_| {
        format!(
            "is not {} (what {} needs): not an object file of any known format",
            platform.wanted(),
            platform.folder()
        )
    })?;
    let arches: Vec<(Architecture, Result<&[u8], object::Error>)> = match kind {
        FileKind::MachOFat32 => fat_slices::<FatArch32>(data)?,
        FileKind::MachOFat64 => fat_slices::<FatArch64>(data)?,
        _ => return Ok(data),
    };
    if platform != Platform::Darwin64 {
        return Err(format!(
            "is not {} (what {} needs): it is a universal Mach-O file",
            platform.wanted(),
            platform.folder()
        ));
    }
    let found: Vec<String> = arches.iter().map(|(a, _)| format!("{a:?}")).collect();
    match arches.into_iter().find(|(a, _)| *a == Architecture::X86_64) {
        Some((_, slice)) => slice.map_err(|e| format!("has an unreadable x86-64 slice: {e}")),
        None => Err(format!(
            "is a universal Mach-O file without an x86-64 slice (it has {}): FMI 2.0's darwin64 \
             is x86-64 macOS",
            found.join(", ")
        )),
    }
}

type Slices<'a> = Vec<(Architecture, Result<&'a [u8], object::Error>)>;

fn fat_slices<Fat: FatArch>(data: &[u8]) -> Result<Slices<'_>, String> {
    let fat = MachOFatFile::<Fat>::parse(data)
        .map_err(|e| format!("is an unreadable universal Mach-O file: {e}"))?;
    Ok(fat
        .arches()
        .iter()
        .map(|arch| (arch.architecture(), arch.data(data)))
        .collect())
}

/// "an ELF X86_64 relocatable object", "a PE X86_64 executable", ...
fn describe(file: &object::File) -> String {
    let format = match file.format() {
        BinaryFormat::Elf => "ELF",
        BinaryFormat::Pe => "PE",
        BinaryFormat::MachO => "Mach-O",
        BinaryFormat::Coff => "COFF",
        _ => "object",
    };
    let kind = match file.kind() {
        ObjectKind::Dynamic => "shared library",
        ObjectKind::Executable => "executable",
        ObjectKind::Relocatable => "relocatable object",
        ObjectKind::Core => "core dump",
        _ => "file of unknown kind",
    };
    let bits = if file.is_64() { "64-bit" } else { "32-bit" };
    let article = if matches!(format, "ELF" | "object") {
        "an"
    } else {
        "a"
    };
    format!("{article} {format} {bits} {:?} {kind}", file.architecture())
}

#[cfg(test)]
pub(crate) mod tests;

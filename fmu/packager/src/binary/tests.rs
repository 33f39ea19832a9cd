//! The platform and export checks on small libraries written here byte by byte: an ELF shared
//! object with a dynamic symbol table, a PE32+ DLL with an export directory and a Mach-O dylib
//! with a symbol table (and a universal file around it). They contain no code, only the
//! headers and tables the checks read; nothing binary is checked in.

use super::*;

pub const X86_64: u16 = 62; // EM_X86_64
const AARCH64: u16 = 183; // EM_AARCH64
const ET_REL: u16 = 1;
pub const ET_DYN: u16 = 3;

fn put16(out: &mut Vec<u8>, v: u16) {
    out.extend_from_slice(&v.to_le_bytes());
}
fn put32(out: &mut Vec<u8>, v: u32) {
    out.extend_from_slice(&v.to_le_bytes());
}
fn put64(out: &mut Vec<u8>, v: u64) {
    out.extend_from_slice(&v.to_le_bytes());
}
fn pad_to(out: &mut Vec<u8>, align: usize) {
    while !out.len().is_multiple_of(align) {
        out.push(0);
    }
}

/// A NUL-separated string table starting with an empty string, and each name's offset.
fn string_table<'a>(names: impl IntoIterator<Item = &'a [u8]>) -> (Vec<u8>, Vec<u32>) {
    let mut table = vec![0u8];
    let mut offsets = Vec::new();
    for name in names {
        offsets.push(table.len() as u32);
        table.extend_from_slice(name);
        table.push(0);
    }
    (table, offsets)
}

/// An ELF64 little-endian file of type `e_type` for `machine` whose dynamic symbol table
/// defines `names` as global functions in a `.text` section holding `payload`.
pub fn elf(machine: u16, e_type: u16, names: &[&str], payload: &[u8]) -> Vec<u8> {
    let mut out = vec![0x7f, b'E', b'L', b'F', 2, 1, 1, 0];
    out.resize(16, 0);
    put16(&mut out, e_type);
    put16(&mut out, machine);
    put32(&mut out, 1);
    put64(&mut out, 0); // e_entry
    put64(&mut out, 0); // e_phoff
    let shoff_at = out.len();
    put64(&mut out, 0); // e_shoff, patched below
    put32(&mut out, 0);
    for v in [64u16, 56, 0, 64, 5, 4] {
        put16(&mut out, v); // ehsize, phentsize, phnum, shentsize, shnum, shstrndx
    }
    let text = (out.len(), payload.len());
    out.extend_from_slice(payload);
    let (dynstr, name_offsets) = string_table(names.iter().map(|n| n.as_bytes()));
    let dynstr_at = (out.len(), dynstr.len());
    out.extend_from_slice(&dynstr);
    pad_to(&mut out, 8);
    let dynsym_at = out.len();
    out.extend_from_slice(&[0; 24]);
    for offset in name_offsets {
        put32(&mut out, offset);
        out.push(0x12); // STB_GLOBAL, STT_FUNC
        out.push(0);
        put16(&mut out, 1); // .text
        put64(&mut out, text.0 as u64);
        put64(&mut out, 0);
    }
    let dynsym_len = out.len() - dynsym_at;
    let (shstrtab, sh_names) = string_table([&b".text"[..], b".dynstr", b".dynsym", b".shstrtab"]);
    let shstrtab_at = (out.len(), shstrtab.len());
    out.extend_from_slice(&shstrtab);
    pad_to(&mut out, 8);
    let shoff = out.len() as u64;
    out[shoff_at..shoff_at + 8].copy_from_slice(&shoff.to_le_bytes());
    out.extend_from_slice(&[0; 64]);
    // name, type, flags, offset, size, link, info, align, entsize
    let sections = [
        (sh_names[0], 1, 6, text.0, text.1, 0, 0, 16, 0),
        (sh_names[1], 3, 2, dynstr_at.0, dynstr_at.1, 0, 0, 1, 0),
        (sh_names[2], 11, 2, dynsym_at, dynsym_len, 2, 1, 8, 24),
        (sh_names[3], 3, 0, shstrtab_at.0, shstrtab_at.1, 0, 0, 1, 0),
    ];
    for (name, kind, flags, offset, size, link, info, align, entsize) in sections {
        put32(&mut out, name);
        put32(&mut out, kind);
        put64(&mut out, flags);
        put64(&mut out, 0); // addr
        put64(&mut out, offset as u64);
        put64(&mut out, size as u64);
        put32(&mut out, link);
        put32(&mut out, info);
        put64(&mut out, align);
        put64(&mut out, entsize);
    }
    out
}

pub const PE_AMD64: u16 = 0x8664;
const PE_I386: u16 = 0x14c;
pub const PE_DLL: u16 = 0x2000 | 0x0002 | 0x0020; // DLL, executable image, large address aware
const PE_EXE: u16 = 0x0002 | 0x0020;

/// A PE32+ image for `machine` with `characteristics` whose export directory names `names`;
/// one `.rdata` section holds `payload`, then the export directory.
pub fn pe(machine: u16, characteristics: u16, names: &[&str], payload: &[u8]) -> Vec<u8> {
    const RVA: u32 = 0x1000;
    const RAW: u32 = 0x200;
    // The section: payload, export directory, address/name/ordinal tables, strings.
    let mut names: Vec<&str> = names.to_vec();
    names.sort_unstable();
    let n = names.len() as u32;
    let mut section = payload.to_vec();
    pad_to(&mut section, 8);
    let dir = section.len() as u32;
    let functions = dir + 40;
    let name_pointers = functions + 4 * n;
    let ordinals = name_pointers + 4 * n;
    let dll_name = ordinals + 2 * n;
    let mut strings = b"Test.dll\0".to_vec();
    let mut name_rvas = Vec::new();
    for name in &names {
        name_rvas.push(RVA + dll_name + strings.len() as u32);
        strings.extend_from_slice(name.as_bytes());
        strings.push(0);
    }
    for v in [0, 0, 0, RVA + dll_name, 1, n, n] {
        put32(&mut section, v);
    }
    for v in [RVA + functions, RVA + name_pointers, RVA + ordinals] {
        put32(&mut section, v);
    }
    for _ in 0..n {
        put32(&mut section, RVA); // every function at the payload, outside the directory
    }
    for rva in name_rvas {
        put32(&mut section, rva);
    }
    for i in 0..n {
        put16(&mut section, i as u16);
    }
    section.extend_from_slice(&strings);
    let export_size = section.len() as u32 - dir;
    let virtual_size = section.len() as u32;
    let raw_size = virtual_size.div_ceil(RAW) * RAW;

    let mut out = vec![0u8; 0x40];
    out[0] = b'M';
    out[1] = b'Z';
    out[0x3c..0x40].copy_from_slice(&0x40u32.to_le_bytes());
    out.extend_from_slice(b"PE\0\0");
    put16(&mut out, machine);
    put16(&mut out, 1); // sections
    put32(&mut out, 0);
    put32(&mut out, 0);
    put32(&mut out, 0);
    put16(&mut out, 240); // optional header: 112 + 16 data directories
    put16(&mut out, characteristics);
    put16(&mut out, 0x20b); // PE32+
    put16(&mut out, 0); // linker version
    for v in [0, virtual_size, 0, 0, RVA] {
        put32(&mut out, v); // code, initialised data, uninitialised data, entry, base of code
    }
    put64(&mut out, 0x1_8000_0000); // image base
    put32(&mut out, 0x1000); // section alignment
    put32(&mut out, RAW); // file alignment
    for v in [6u16, 0, 0, 0, 6, 0] {
        put16(&mut out, v); // OS, image, subsystem versions
    }
    put32(&mut out, 0);
    put32(&mut out, RVA + virtual_size.div_ceil(0x1000) * 0x1000); // size of image
    put32(&mut out, RAW); // size of headers
    put32(&mut out, 0); // checksum
    put16(&mut out, 2); // subsystem: GUI
    put16(&mut out, 0x0160); // high entropy VA, dynamic base, NX compatible
    for v in [0x10_0000u64, 0x1000, 0x10_0000, 0x1000] {
        put64(&mut out, v); // stack and heap reserve and commit
    }
    put32(&mut out, 0);
    put32(&mut out, 16);
    put32(&mut out, RVA + dir); // export directory
    put32(&mut out, export_size);
    out.extend_from_slice(&[0; 15 * 8]);
    out.extend_from_slice(b".rdata\0\0");
    for v in [virtual_size, RVA, raw_size, RAW, 0, 0] {
        put32(&mut out, v);
    }
    put16(&mut out, 0);
    put16(&mut out, 0);
    put32(&mut out, 0x4000_0040); // initialised data, readable
    out.resize(RAW as usize, 0);
    out.extend_from_slice(&section);
    out.resize((RAW + raw_size) as usize, 0);
    out
}

pub const CPU_X86_64: u32 = 0x0100_0007;
const CPU_ARM64: u32 = 0x0100_000c;
pub const MH_DYLIB: u32 = 6;
const MH_BUNDLE: u32 = 8;

/// A 64-bit Mach-O file of `filetype` for `cputype` whose symbol table defines `names` (the C
/// names: the leading underscore is added here) in a `__TEXT,__text` section holding `payload`.
pub fn macho(cputype: u32, filetype: u32, names: &[&str], payload: &[u8]) -> Vec<u8> {
    const HEADER: u32 = 32;
    const SEGMENT: u32 = 72 + 80;
    const SYMTAB: u32 = 24;
    let text = HEADER + SEGMENT + SYMTAB;
    let symbols = (text + payload.len() as u32).div_ceil(8) * 8;
    let underscored: Vec<Vec<u8>> = names.iter().map(|n| format!("_{n}").into_bytes()).collect();
    let (strings, offsets) = string_table(underscored.iter().map(|n| n.as_slice()));
    let strings_at = symbols + 16 * names.len() as u32;
    let end = strings_at + strings.len() as u32;

    let mut out = Vec::new();
    let subtype = if cputype == CPU_X86_64 { 3 } else { 0 };
    for v in [
        0xfeed_facf,
        cputype,
        subtype,
        filetype,
        2,
        SEGMENT + SYMTAB,
        0,
        0,
    ] {
        put32(&mut out, v);
    }
    put32(&mut out, 0x19); // LC_SEGMENT_64
    put32(&mut out, SEGMENT);
    out.extend_from_slice(b"__TEXT\0\0\0\0\0\0\0\0\0\0");
    for v in [0u64, u64::from(end), 0, u64::from(end)] {
        put64(&mut out, v); // vmaddr, vmsize, fileoff, filesize
    }
    for v in [5u32, 5, 1, 0] {
        put32(&mut out, v); // maxprot, initprot, nsects, flags
    }
    out.extend_from_slice(b"__text\0\0\0\0\0\0\0\0\0\0");
    out.extend_from_slice(b"__TEXT\0\0\0\0\0\0\0\0\0\0");
    put64(&mut out, u64::from(text));
    put64(&mut out, payload.len() as u64);
    for v in [text, 0, 0, 0, 0x8000_0400, 0, 0, 0] {
        put32(&mut out, v); // offset, align, reloff, nreloc, flags (code), reserved
    }
    for v in [
        2,
        SYMTAB,
        symbols,
        names.len() as u32,
        strings_at,
        strings.len() as u32,
    ] {
        put32(&mut out, v); // LC_SYMTAB
    }
    assert_eq!(out.len() as u32, text);
    out.extend_from_slice(payload);
    pad_to(&mut out, 8);
    for offset in offsets {
        put32(&mut out, offset);
        out.push(0x0f); // N_SECT | N_EXT
        out.push(1);
        put16(&mut out, 0);
        put64(&mut out, u64::from(text));
    }
    out.extend_from_slice(&strings);
    out
}

/// A universal (fat) Mach-O file holding `slices`, each aligned to 4096 bytes.
pub fn universal(slices: &[(u32, Vec<u8>)]) -> Vec<u8> {
    let mut out = Vec::new();
    out.extend_from_slice(&0xcafe_babeu32.to_be_bytes());
    out.extend_from_slice(&(slices.len() as u32).to_be_bytes());
    let mut offset = 4096u32;
    for (cputype, slice) in slices {
        let subtype = if *cputype == CPU_X86_64 { 3 } else { 0 };
        for v in [*cputype, subtype, offset, slice.len() as u32, 12] {
            out.extend_from_slice(&v.to_be_bytes());
        }
        offset = (offset + slice.len() as u32).div_ceil(4096) * 4096;
    }
    for (_, slice) in slices {
        out.resize(out.len().div_ceil(4096) * 4096, 0);
        out.extend_from_slice(slice);
    }
    out
}

/// Every function of an FMU with both interfaces, and the same without fmi2DoStep.
pub fn all_functions() -> Vec<&'static str> {
    let mut all = COMMON_FUNCTIONS.to_vec();
    all.extend_from_slice(CO_SIMULATION_FUNCTIONS);
    all.extend_from_slice(MODEL_EXCHANGE_FUNCTIONS);
    all
}
pub fn without_do_step() -> Vec<&'static str> {
    all_functions()
        .into_iter()
        .filter(|f| *f != "fmi2DoStep")
        .collect()
}

#[test]
fn good_libraries_of_each_platform_are_accepted() {
    let all = all_functions();
    let cases = [
        (Platform::Linux64, elf(X86_64, ET_DYN, &all, b"x")),
        (Platform::Win64, pe(PE_AMD64, PE_DLL, &all, b"x")),
        (Platform::Darwin64, macho(CPU_X86_64, MH_DYLIB, &all, b"x")),
    ];
    for (platform, library) in cases {
        assert_eq!(
            check_library(platform, &library, &all),
            Ok(()),
            "{platform:?}"
        );
    }
}

#[test]
fn an_elf_shared_object_is_refused_for_win64_and_darwin64() {
    let all = all_functions();
    let so = elf(X86_64, ET_DYN, &all, b"x");
    let error = check_library(Platform::Win64, &so, &all).unwrap_err();
    assert_eq!(
        error,
        "is not a PE x86-64 DLL (what win64 needs): it is an ELF 64-bit X86_64 shared library"
    );
    let error = check_library(Platform::Darwin64, &so, &all).unwrap_err();
    assert!(error.starts_with("is not a Mach-O x86-64 dylib"), "{error}");
}

#[test]
fn a_library_without_fmi2_do_step_is_refused_on_every_platform() {
    let all = all_functions();
    let some = without_do_step();
    let cases = [
        (Platform::Linux64, elf(X86_64, ET_DYN, &some, b"x")),
        (Platform::Win64, pe(PE_AMD64, PE_DLL, &some, b"x")),
        (Platform::Darwin64, macho(CPU_X86_64, MH_DYLIB, &some, b"x")),
    ];
    for (platform, library) in cases {
        let error = check_library(platform, &library, &all).unwrap_err();
        assert_eq!(
            error,
            "does not export 1 of the 44 FMI 2.0 functions the FMU's modelDescription.xml \
             promises: fmi2DoStep",
            "{platform:?}"
        );
    }
}

#[test]
fn on_mach_o_only_the_underscored_name_counts() {
    // A dylib whose symbols lack the C compiler's underscore does not export the C functions.
    let all = all_functions();
    let mut library = macho(CPU_X86_64, MH_DYLIB, &all, b"x");
    let from = library
        .windows(12)
        .position(|w| w == b"_fmi2DoStep\0")
        .unwrap();
    library[from] = b'x';
    let error = check_library(Platform::Darwin64, &library, &all).unwrap_err();
    assert!(error.ends_with("promises: fmi2DoStep"), "{error}");
}

#[test]
fn non_libraries_and_other_architectures_are_refused() {
    let all = all_functions();
    let cases = [
        (
            Platform::Linux64,
            elf(X86_64, ET_REL, &all, b"x"),
            "it is an ELF 64-bit X86_64 relocatable object",
        ),
        (
            Platform::Linux64,
            elf(AARCH64, ET_DYN, &all, b"x"),
            "it is an ELF 64-bit Aarch64 shared library",
        ),
        (
            Platform::Win64,
            pe(PE_AMD64, PE_EXE, &all, b"x"),
            "it is a PE 64-bit X86_64 executable",
        ),
        (
            Platform::Win64,
            pe(PE_I386, PE_DLL, &all, b"x"),
            "it is a PE 64-bit I386 shared library",
        ),
        (
            Platform::Darwin64,
            macho(CPU_ARM64, MH_DYLIB, &all, b"x"),
            "it is a Mach-O 64-bit Aarch64 shared library",
        ),
        (
            Platform::Darwin64,
            macho(CPU_X86_64, MH_BUNDLE, &all, b"x"),
            "it is a Mach-O 64-bit X86_64 file of unknown kind",
        ),
        (
            Platform::Win64,
            b"MZ but not really a DLL".to_vec(),
            "is not a PE x86-64 DLL (what win64 needs)",
        ),
        (
            Platform::Linux64,
            b"#!/bin/sh\necho not a library\n".to_vec(),
            "not an object file of any known format",
        ),
    ];
    for (platform, data, expected) in cases {
        let error = check_library(platform, &data, &all).unwrap_err();
        assert!(error.contains(expected), "{platform:?}: {error}");
    }
}

#[test]
fn a_universal_dylib_is_checked_by_its_x86_64_slice() {
    let all = all_functions();
    let good = universal(&[
        (CPU_ARM64, macho(CPU_ARM64, MH_DYLIB, &[], b"x")),
        (CPU_X86_64, macho(CPU_X86_64, MH_DYLIB, &all, b"x")),
    ]);
    assert_eq!(check_library(Platform::Darwin64, &good, &all), Ok(()));
    let incomplete = universal(&[(
        CPU_X86_64,
        macho(CPU_X86_64, MH_DYLIB, &without_do_step(), b"x"),
    )]);
    let error = check_library(Platform::Darwin64, &incomplete, &all).unwrap_err();
    assert!(error.ends_with("fmi2DoStep"), "{error}");
    let arm_only = universal(&[(CPU_ARM64, macho(CPU_ARM64, MH_DYLIB, &all, b"x"))]);
    let error = check_library(Platform::Darwin64, &arm_only, &all).unwrap_err();
    assert!(
        error.contains("without an x86-64 slice (it has Aarch64)"),
        "{error}"
    );
    let error = check_library(Platform::Win64, &good, &all).unwrap_err();
    assert!(error.ends_with("it is a universal Mach-O file"), "{error}");
}

#[test]
fn the_promised_functions_follow_the_interface_types_of_the_description() {
    let stamp = "2024-01-02T03:04:05Z";
    let both = promised_functions(&rotor_aux_bearing::interface::INTERFACE.fmi2_xml(stamp));
    assert_eq!(
        both.len(),
        44,
        "RotorAuxBearing: Co-Simulation and Model Exchange"
    );
    assert!(both.contains(&"fmi2DoStep") && both.contains(&"fmi2GetDerivatives"));
    let cs = promised_functions(&amb_controller::interface::INTERFACE.fmi2_xml(stamp));
    assert_eq!(cs.len(), 34, "AmbController: Co-Simulation only");
    assert!(!cs.contains(&"fmi2GetDerivatives"));
}

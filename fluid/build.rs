//! Copies CoolProp's bundled Linux x86-64 library to `OUT_DIR` and makes it
//! load on a glibc older than the one it was built against.
//!
//! coolprop-sys-linux-x86-64 8.0 ships a `libCoolProp.so` built with glibc
//! 2.38 and GCC 13: it asks for `GLIBC_2.38` (the C23 `__isoc23_strto*`
//! family and a new version of `fmod`) and `GLIBCXX_3.4.32`
//! (`std::ios_base_library_init`), and `dlopen` refuses it on Debian 12
//! (glibc 2.36, GCC 12), the machine this project is built and tested on.
//! Every other version it asks for is older. The copy is edited in place,
//! nothing is resized:
//!
//! * the two version requirements become weak (`VER_FLG_WEAK`), so that
//!   the loader does not insist on them;
//! * `__isoc23_strtol` and its siblings are bound by name to `strtol` etc.
//!   (the name points at its own suffix in `.dynstr`): the C23 versions
//!   differ only in also accepting a `0b` prefix, which CoolProp's numbers
//!   never carry;
//! * `std::ios_base_library_init` becomes a weak reference: GCC 13's
//!   `<iostream>` refers to it only to pull in the stream initialisation,
//!   which GCC 12's libstdc++ does by itself; it is never called;
//! * every other symbol of those versions (`fmod`) is bound without a
//!   version, to the library's default one: the same function.
//!
//! On a glibc >= 2.38 the edited copy binds to the same functions as the
//! original. Other platforms use coolprop-sys's library as shipped.

use std::{env, fs, path::PathBuf};

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo::rustc-check-cfg=cfg(patched_coolprop)");
    #[cfg(all(target_os = "linux", target_arch = "x86_64"))]
    {
        let os = env::var("CARGO_CFG_TARGET_OS").unwrap_or_default();
        let arch = env::var("CARGO_CFG_TARGET_ARCH").unwrap_or_default();
        if os == "linux" && arch == "x86_64" {
            patch_library();
        }
    }
}

#[cfg(all(target_os = "linux", target_arch = "x86_64"))]
fn patch_library() {
    let source = PathBuf::from(coolprop_sys_linux_x86_64::COOLPROP_PATH);
    println!("cargo:rerun-if-changed={}", source.display());
    let mut image = fs::read(&source).unwrap_or_else(|e| {
        panic!(
            "cannot read CoolProp's bundled library {}: {e}",
            source.display()
        )
    });
    let report = elf::relax(&mut image, &["GLIBC_2.38", "GLIBCXX_3.4.32"])
        .unwrap_or_else(|e| panic!("cannot patch {}: {e}", source.display()));
    let out = PathBuf::from(env::var("OUT_DIR").expect("cargo sets OUT_DIR"));
    let target = out.join("libCoolProp.so");
    fs::write(&target, &image).expect("the patched CoolProp library is written to OUT_DIR");
    // What was changed, for whoever wonders (not a warning on every build).
    fs::write(out.join("libCoolProp.patch.txt"), report.join("\n") + "\n")
        .expect("the patch report is written to OUT_DIR");
    println!("cargo:rustc-cfg=patched_coolprop");
    println!(
        "cargo:rustc-env=STICTION_COOLPROP_PATCHED={}",
        target.display()
    );
}

#[cfg(all(target_os = "linux", target_arch = "x86_64"))]
mod elf {
    const SHT_DYNSYM: u32 = 11;
    const SHT_GNU_VERNEED: u32 = 0x6fff_fffe;
    const SHT_GNU_VERSYM: u32 = 0x6fff_ffff;
    const VER_FLG_WEAK: u16 = 0x2;
    const STB_WEAK: u8 = 2;
    const C23_PREFIX: &str = "__isoc23_";
    const IOS_INIT: &str = "_ZSt21ios_base_library_initv";

    fn u16_at(b: &[u8], o: usize) -> u16 {
        u16::from_le_bytes([b[o], b[o + 1]])
    }
    fn u32_at(b: &[u8], o: usize) -> u32 {
        u32::from_le_bytes(b[o..o + 4].try_into().expect("4 bytes"))
    }
    fn u64_at(b: &[u8], o: usize) -> usize {
        u64::from_le_bytes(b[o..o + 8].try_into().expect("8 bytes")) as usize
    }
    fn cstr(b: &[u8], o: usize) -> String {
        let end = b[o..]
            .iter()
            .position(|&c| c == 0)
            .map_or(b.len(), |e| o + e);
        String::from_utf8_lossy(&b[o..end]).into_owned()
    }

    struct Section {
        kind: u32,
        offset: usize,
        size: usize,
        link: usize,
    }

    /// Relaxes the requirements on `versions` as the module comment says;
    /// returns what it changed, one line per change (nothing if the
    /// library does not ask for them).
    pub fn relax(b: &mut [u8], versions: &[&str]) -> Result<Vec<String>, String> {
        if b.len() < 64 || &b[..4] != b"\x7fELF" || b[4] != 2 || b[5] != 1 {
            return Err("not a little-endian ELF64 file".into());
        }
        let (shoff, shentsize, shnum) = (u64_at(b, 0x28), u16_at(b, 0x3A), u16_at(b, 0x3C));
        let sections: Vec<Section> = (0..shnum as usize)
            .map(|i| {
                let o = shoff + i * shentsize as usize;
                Section {
                    kind: u32_at(b, o + 4),
                    offset: u64_at(b, o + 24),
                    size: u64_at(b, o + 32),
                    link: u32_at(b, o + 40) as usize,
                }
            })
            .collect();
        let find = |kind| {
            sections
                .iter()
                .find(|s| s.kind == kind)
                .ok_or(format!("no section of type {kind:#x}"))
        };
        let (dynsym, verneed, versym) = (
            find(SHT_DYNSYM)?,
            find(SHT_GNU_VERNEED)?,
            find(SHT_GNU_VERSYM)?,
        );
        let dynstr = sections[dynsym.link].offset;
        let mut report = Vec::new();
        let mut relaxed = Vec::new();
        let mut need = verneed.offset;
        loop {
            let (count, aux, next) = (
                u16_at(b, need + 2),
                u32_at(b, need + 8),
                u32_at(b, need + 12),
            );
            let mut a = need + aux as usize;
            for _ in 0..count {
                let name = cstr(b, dynstr + u32_at(b, a + 8) as usize);
                if versions.contains(&name.as_str()) {
                    let flags = u16_at(b, a + 4) | VER_FLG_WEAK;
                    b[a + 4..a + 6].copy_from_slice(&flags.to_le_bytes());
                    relaxed.push(u16_at(b, a + 6));
                    report.push(format!("{name} made a weak requirement"));
                }
                let step = u32_at(b, a + 12) as usize;
                if step == 0 {
                    break;
                }
                a += step;
            }
            if next == 0 {
                break;
            }
            need += next as usize;
        }
        for i in 0..dynsym.size / 24 {
            let v = versym.offset + 2 * i;
            if !relaxed.contains(&(u16_at(b, v) & 0x7fff)) {
                continue;
            }
            let sym = dynsym.offset + 24 * i;
            let name_offset = u32_at(b, sym);
            let name = cstr(b, dynstr + name_offset as usize);
            // Index 1: global, no version.
            b[v..v + 2].copy_from_slice(&1u16.to_le_bytes());
            if let Some(plain) = name.strip_prefix(C23_PREFIX) {
                let to = name_offset + C23_PREFIX.len() as u32;
                b[sym..sym + 4].copy_from_slice(&to.to_le_bytes());
                report.push(format!("{name} bound to {plain}"));
            } else if name == IOS_INIT {
                b[sym + 4] = (STB_WEAK << 4) | (b[sym + 4] & 0xf);
                report.push(format!("{name} made a weak reference"));
            } else {
                report.push(format!("{name} bound without a version"));
            }
        }
        Ok(report)
    }
}

//! Reading user input files with bounded resources: only regular files, only up to a size
//! cap, a leading UTF-8 byte-order mark accepted.

use std::io::Read;

use crate::error::{Error, Result};

/// Largest flux, velocity or inflow file read, in bytes. A family file is a few hundred
/// bytes; 1 MiB leaves room for long comments and generated formulas (the formula itself
/// is capped at [`crate::expr::MAX_FORMULA_CHARS`]) while `/dev/zero` as a flux file stops at once.
pub const MAX_INPUT_FILE_BYTES: u64 = 1 << 20;

/// The UTF-8 byte-order mark some editors write at the start of a text file.
const BOM: char = '\u{feff}';

/// Read `path` as UTF-8 text if it is a regular file of at most [`MAX_INPUT_FILE_BYTES`]
/// bytes (devices, FIFOs and directories are refused without reading, so `/dev/urandom`
/// or a FIFO cannot hang the reader). A leading byte-order mark is dropped.
pub fn read_text_file(path: &str) -> Result<String> {
    let io = |e: std::io::Error| Error::Io {
        path: path.to_string(),
        message: e.to_string(),
    };
    let meta = std::fs::metadata(path).map_err(io)?;
    if !meta.is_file() {
        return Err(Error::NotARegularFile {
            path: path.to_string(),
        });
    }
    if meta.len() > MAX_INPUT_FILE_BYTES {
        return Err(Error::FileTooLarge {
            path: path.to_string(),
            bytes: meta.len(),
            limit: MAX_INPUT_FILE_BYTES,
        });
    }
    // The file may grow between the check and the read: read at most one byte past the cap.
    let file = std::fs::File::open(path).map_err(io)?;
    let mut bytes = Vec::new();
    file.take(MAX_INPUT_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() as u64 > MAX_INPUT_FILE_BYTES {
        return Err(Error::FileTooLarge {
            path: path.to_string(),
            bytes: bytes.len() as u64,
            limit: MAX_INPUT_FILE_BYTES,
        });
    }
    let text = String::from_utf8(bytes).map_err(|e| Error::NotUtf8 {
        path: path.to_string(),
        byte_offset: e.utf8_error().valid_up_to(),
    })?;
    Ok(match text.strip_prefix(BOM) {
        Some(rest) => rest.to_string(),
        None => text,
    })
}

/// Drop a leading byte-order mark from text that did not come through [`read_text_file`].
pub fn strip_bom(text: &str) -> &str {
    text.strip_prefix(BOM).unwrap_or(text)
}

/// Most memory a requested grid, sample set or output may need, in bytes: a twelfth of the
/// 24 GiB machine the project runs on, so that a mistyped grid of 10^9 points is refused
/// before allocation instead of aborting the process (or the machine).
pub const MAX_REQUEST_BYTES: u128 = 2 << 30;

/// Check that `count` items of about `bytes_each` bytes fit in [`MAX_REQUEST_BYTES`];
/// `what` names the count in field names (`points`, `nx * nz`), which the error writes
/// through [`crate::error::Error::message_with`].
pub fn check_memory(what: &str, count: u128, bytes_each: u128) -> Result<()> {
    let bytes = count.saturating_mul(bytes_each);
    if bytes > MAX_REQUEST_BYTES {
        return Err(Error::TooLarge {
            what: what.to_string(),
            count,
            bytes,
            limit: MAX_REQUEST_BYTES,
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tmp(name: &str, bytes: &[u8]) -> String {
        let dir = std::env::temp_dir().join(format!("segflux-input-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join(name);
        std::fs::write(&p, bytes).unwrap();
        p.to_string_lossy().into_owned()
    }

    #[test]
    fn devices_and_directories_are_refused_without_reading() {
        for p in ["/dev/zero", "/dev/urandom", "/dev/null"] {
            if std::path::Path::new(p).exists() {
                assert!(
                    matches!(read_text_file(p), Err(Error::NotARegularFile { .. })),
                    "{p}"
                );
            }
        }
        let d = std::env::temp_dir();
        assert!(matches!(
            read_text_file(d.to_str().unwrap()),
            Err(Error::NotARegularFile { .. })
        ));
    }

    #[test]
    fn memory_estimates_refuse_huge_requests() {
        assert!(check_memory("points", 1000, 200).is_ok());
        let e = check_memory("nx * nz", 100_000 * 100_000, 64).unwrap_err();
        assert!(
            matches!(
                e,
                Error::TooLarge {
                    count: 10_000_000_000,
                    ..
                }
            ),
            "{e}"
        );
        assert!(
            e.to_string().starts_with("nx * nz = 10000000000 needs"),
            "{e}"
        );
        // A front end names the fields its own way, and only the fields.
        let flags = |f: &str| format!("<{f}>");
        assert!(
            e.message_with(&flags)
                .starts_with("<nx> * <nz> = 10000000000 needs about 640000000000 bytes"),
            "{}",
            e.message_with(&flags)
        );
        assert!(check_memory("x", u128::MAX, 2).is_err());
    }

    #[test]
    fn large_files_are_refused() {
        let p = tmp("big.ron", &vec![b' '; MAX_INPUT_FILE_BYTES as usize + 1]);
        let e = read_text_file(&p).unwrap_err();
        assert!(
            matches!(e, Error::FileTooLarge { bytes, limit, .. } if bytes == limit + 1),
            "{e}"
        );
        assert!(e.to_string().contains("1048576"), "{e}");
    }

    #[test]
    fn bom_is_dropped_and_invalid_utf8_located() {
        let p = tmp("bom.ron", "\u{feff}(a: 1)".as_bytes());
        assert_eq!(read_text_file(&p).unwrap(), "(a: 1)");
        let p = tmp("bad.ron", b"(a: \xff)");
        assert!(matches!(
            read_text_file(&p),
            Err(Error::NotUtf8 { byte_offset: 4, .. })
        ));
        assert_eq!(strip_bom("\u{feff}x"), "x");
    }
}

//! Writing an output file so that a failure never leaves a damaged file behind.
//!
//! Every file weft writes goes through [`write_file`]:
//!
//! - A regular file, or a path that does not exist yet, is written to a temporary file in
//!   the same folder (`.NAME.XXXXXX.tmp`), flushed to disk and renamed over the path (then
//!   the folder is flushed too, on Unix). Readers see the old file or the whole new one,
//!   never a prefix; a failed write (a full disk, a closed pipe in the writer, any error)
//!   removes the temporary and leaves an existing file byte for byte as it was. The new
//!   file keeps the old one's permissions; a new path gets what `File::create` would give
//!   (0666 less the umask on Unix). An existing file that cannot be opened for writing is
//!   refused as before, although the rename itself would succeed.
//! - A symbolic link is followed: its target is replaced and the link stays a link.
//! - An existing path that is not a regular file (`/dev/null`, `/dev/stdout`, a named pipe,
//!   a terminal) is written in place: renaming over it would replace the device or pipe by
//!   a plain file, and such a path has no previous content to keep.
//!
//! A process killed during the write (Ctrl-C) leaves the old file intact and the hidden
//! temporary behind.

use crate::error::{Error, Result};
use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

/// Writes the bytes `write` produces to `path` atomically (see the module docs). A failure
/// is `Io` naming the path and the cause; `path` is then unchanged.
pub fn write_file(
    path: impl AsRef<Path>,
    write: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> Result<()> {
    let path = path.as_ref();
    write_io(path, write).map_err(|e| Error::io(format!("cannot write {}: {e}", path.display())))
}

fn write_io(path: &Path, write: impl FnOnce(&mut dyn Write) -> io::Result<()>) -> io::Result<()> {
    let existing = match std::fs::metadata(path) {
        Ok(meta) if !meta.is_file() => return write_in_place(path, write),
        Ok(meta) => Some(meta),
        Err(e) if e.kind() == io::ErrorKind::NotFound => None,
        Err(e) => return Err(e),
    };
    let target = resolve_link(path)?;
    if existing.is_some() {
        // The rename needs only the folder to be writable; keep the file's own protection.
        std::fs::OpenOptions::new().write(true).open(&target)?;
    }
    let folder = match target.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let name = target
        .file_name()
        .ok_or_else(|| io::Error::new(io::ErrorKind::InvalidInput, "the path names no file"))?;
    let prefix = format!(".{}.", name.to_string_lossy());
    let mut builder = tempfile::Builder::new();
    builder.prefix(&prefix).suffix(".tmp");
    #[cfg(unix)]
    if existing.is_none() {
        use std::os::unix::fs::PermissionsExt;
        // The mode is passed to open(2), so the umask applies as it does for File::create.
        builder.permissions(std::fs::Permissions::from_mode(0o666));
    }
    let mut temp = builder.tempfile_in(folder).map_err(|e| {
        // tempfile appends ` at path "<random name>"`; the folder says more.
        let text = e.to_string();
        let cause = text.split(" at path ").next().unwrap_or(&text);
        io::Error::new(
            e.kind(),
            format!("cannot create a file in {}: {cause}", folder.display()),
        )
    })?;
    if let Some(meta) = &existing {
        temp.as_file().set_permissions(meta.permissions())?;
    }
    {
        let mut out = BufWriter::with_capacity(1 << 16, temp.as_file_mut());
        write(&mut out)?;
        out.flush()?;
    }
    temp.as_file().sync_all()?;
    // On failure the PersistError holds the temporary, which its drop removes.
    temp.persist(&target).map_err(|e| e.error)?;
    sync_folder(folder);
    Ok(())
}

/// The file a symbolic link points to (the path itself when it is no link).
fn resolve_link(path: &Path) -> io::Result<PathBuf> {
    let is_link = std::fs::symlink_metadata(path)
        .map(|m| m.file_type().is_symlink())
        .unwrap_or(false);
    if !is_link {
        return Ok(path.to_path_buf());
    }
    match std::fs::canonicalize(path) {
        Ok(real) => Ok(real),
        // A dangling link: create the file it names, as opening it for writing would.
        Err(_) => {
            let to = std::fs::read_link(path)?;
            Ok(path.parent().map(|d| d.join(&to)).unwrap_or(to))
        }
    }
}

/// Writes straight into a device, pipe or terminal (no temporary, no fsync: pipes and
/// terminals cannot be synced).
fn write_in_place(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> io::Result<()> {
    let mut out = BufWriter::with_capacity(1 << 16, File::create(path)?);
    write(&mut out)?;
    out.flush()
}

/// Makes the rename durable. Best effort: the new file is already in place, and some file
/// systems cannot sync a folder, so a failure here is no failure of the write.
fn sync_folder(folder: &Path) {
    #[cfg(unix)]
    if let Ok(d) = File::open(folder) {
        let _ = d.sync_all();
    }
    #[cfg(not(unix))]
    let _ = folder;
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::ErrorKind;

    fn unique_dir(tag: &str) -> PathBuf {
        use std::sync::atomic::{AtomicU32, Ordering};
        static N: AtomicU32 = AtomicU32::new(0);
        let dir = std::env::temp_dir().join(format!(
            "weft-atomic-{tag}-{}-{}",
            std::process::id(),
            N.fetch_add(1, Ordering::Relaxed)
        ));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    /// A disk that fills up after `room` bytes.
    struct FullAfter<'a> {
        inner: &'a mut dyn Write,
        room: usize,
    }

    impl Write for FullAfter<'_> {
        fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
            if self.room == 0 {
                return Err(io::Error::other("no space left on device (simulated)"));
            }
            let n = buf.len().min(self.room);
            self.room -= n;
            self.inner.write(&buf[..n])
        }
        fn flush(&mut self) -> io::Result<()> {
            self.inner.flush()
        }
    }

    /// 200 kB of OBJ-like lines, more than the write buffer holds.
    fn lines(w: &mut dyn Write) -> io::Result<()> {
        for i in 0..10_000 {
            writeln!(w, "v {i} {} {}", i * 2, i * 3)?;
        }
        Ok(())
    }

    #[test]
    fn a_new_file_is_written_whole_and_no_temporary_stays() {
        let dir = unique_dir("new");
        let path = dir.join("out.obj");
        write_file(&path, |w| w.write_all(b"v 0 0 0\n")).unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"v 0 0 0\n");
        assert_eq!(names(&dir), ["out.obj"]);
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn a_full_disk_keeps_the_old_file_byte_for_byte_and_removes_the_temporary() {
        let dir = unique_dir("full");
        let path = dir.join("out.obj");
        let old: Vec<u8> = (0..=255u8).cycle().take(5000).collect();
        std::fs::write(&path, &old).unwrap();
        // Fails after 100 kB: past the 64 kB buffer, so bytes did reach the temporary.
        let e = write_file(&path, |w| {
            lines(&mut FullAfter {
                inner: w,
                room: 100_000,
            })
        })
        .unwrap_err();
        assert_eq!(e.kind, ErrorKind::Io);
        assert!(
            e.message.contains(&path.display().to_string()) && e.message.contains("no space"),
            "{}",
            e.message
        );
        assert_eq!(std::fs::read(&path).unwrap(), old);
        assert_eq!(names(&dir), ["out.obj"]);
        // Also when there is no old file: nothing appears.
        let fresh = dir.join("fresh.obj");
        assert!(write_file(&fresh, |w| lines(&mut FullAfter { inner: w, room: 10 })).is_err());
        assert_eq!(names(&dir), ["out.obj"]);
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[cfg(unix)]
    #[test]
    fn permissions_are_kept_and_links_stay_links() {
        use std::os::unix::fs::PermissionsExt;
        let dir = unique_dir("perm");
        // A new file gets what File::create gives (0666 less this process's umask).
        let plain = dir.join("plain");
        File::create(&plain).unwrap();
        let new = dir.join("new.obj");
        write_file(&new, lines).unwrap();
        let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o7777;
        assert_eq!(mode(&new), mode(&plain));
        // An existing file keeps its own mode.
        std::fs::set_permissions(&new, std::fs::Permissions::from_mode(0o640)).unwrap();
        write_file(&new, |w| w.write_all(b"second\n")).unwrap();
        assert_eq!(mode(&new), 0o640);
        assert_eq!(std::fs::read(&new).unwrap(), b"second\n");
        // Through a link: the target changes, the link stays.
        let link = dir.join("link.obj");
        std::os::unix::fs::symlink("new.obj", &link).unwrap();
        write_file(&link, |w| w.write_all(b"third\n")).unwrap();
        assert!(std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink());
        assert_eq!(std::fs::read(&new).unwrap(), b"third\n");
        assert_eq!(names(&dir), ["link.obj", "new.obj", "plain"]);
        std::fs::remove_dir_all(dir).unwrap();
    }

    /// Every library writer that takes a path goes through [`write_file`]: the file is
    /// replaced by a new one (a new inode; a hard link to the old file keeps the old bytes),
    /// not truncated and rewritten in place.
    #[cfg(unix)]
    #[test]
    fn every_path_writer_replaces_the_file_instead_of_rewriting_it() {
        use crate::export::{self, DxfOptions, FaceField, SvgOptions};
        use crate::io::obj::{write_obj_corner_uv, CornerUv};
        use std::os::unix::fs::MetadataExt;
        let (mesh, uv) = crate::generate::plane(3, 2, 3.0, 2.0);
        let piece = crate::Piece::new(&mesh, &uv, &Default::default()).unwrap();
        let cut = crate::mesh::cut_to_disk(&mesh).unwrap();
        let metrics =
            crate::metrics::face_metrics(&mesh, &crate::geometry::FaceGeometry::new(&mesh), &uv);
        let corner = CornerUv {
            texcoords: uv.clone(),
            corners: mesh.triangles().to_vec(),
        };
        let svg = SvgOptions::default();
        type Writer<'a> = Box<dyn Fn(&Path) -> Result<()> + 'a>;
        let writers: Vec<(&str, Writer)> = vec![
            (
                "write_obj",
                Box::new(|p| crate::io::write_obj(p, &mesh, &uv)),
            ),
            (
                "write_obj_cut",
                Box::new(|p| crate::io::obj::write_obj_cut(p, &cut, &uv)),
            ),
            (
                "write_pattern_svg",
                Box::new(|p| export::write_pattern_svg(p, &piece, &svg)),
            ),
            (
                "write_field_svg",
                Box::new(|p| {
                    export::write_field_svg(p, &mesh, &uv, &metrics, FaceField::Shear, &svg)
                }),
            ),
            (
                "write_dxf",
                Box::new(|p| export::write_dxf(p, &piece, &DxfOptions::default())),
            ),
            (
                "write_obj_corner_uv",
                Box::new(|p| write_obj_corner_uv(p, &mesh, mesh.positions(), &corner)),
            ),
        ];
        let dir = unique_dir("writers");
        for (name, write) in &writers {
            let path = dir.join(name);
            let keep = dir.join(format!("{name}.old"));
            std::fs::write(&path, "old\n").unwrap();
            std::fs::hard_link(&path, &keep).unwrap();
            let before = std::fs::metadata(&path).unwrap().ino();
            write(&path).unwrap();
            assert_ne!(std::fs::metadata(&path).unwrap().ino(), before, "{name}");
            assert_eq!(std::fs::read(&keep).unwrap(), b"old\n", "{name}");
            assert!(std::fs::read(&path).unwrap().len() > 100, "{name}");
        }
        assert_eq!(names(&dir).len(), 2 * writers.len(), "no temporaries stay");
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[cfg(unix)]
    #[test]
    fn devices_are_written_in_place_and_stay_devices() {
        use std::os::unix::fs::FileTypeExt;
        let null = Path::new("/dev/null");
        if !null.exists() {
            return;
        }
        write_file(null, lines).unwrap();
        assert!(std::fs::metadata(null)
            .unwrap()
            .file_type()
            .is_char_device());
        let full = Path::new("/dev/full");
        if full.exists() {
            let e = write_file(full, lines).unwrap_err();
            assert!(
                e.message.starts_with("cannot write /dev/full: "),
                "{}",
                e.message
            );
            assert!(std::fs::metadata(full)
                .unwrap()
                .file_type()
                .is_char_device());
        }
    }
}

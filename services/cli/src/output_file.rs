//! An output file that appears whole or not at all: written to a temporary file beside
//! it, renamed over it on [`OutputFile::commit`], removed if dropped before that. A
//! reader never sees a half-written or empty file after a failed run.

use std::fs::{self, File};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

/// See the module docs.
#[derive(Debug)]
pub struct OutputFile {
    dest: PathBuf,
    tmp: PathBuf,
    writer: BufWriter<File>,
    committed: bool,
}

impl OutputFile {
    /// Creates the temporary file beside `dest` (so a bad directory fails now).
    pub fn create(dest: &Path) -> io::Result<Self> {
        let name = dest
            .file_name()
            .ok_or_else(|| io::Error::new(io::ErrorKind::InvalidInput, "not a file name"))?;
        let mut tmp_name = std::ffi::OsString::from(".");
        tmp_name.push(name);
        tmp_name.push(format!(".tmp-{}", std::process::id()));
        let tmp = dest.with_file_name(tmp_name);
        let file = File::create(&tmp)?;
        Ok(OutputFile {
            dest: dest.to_path_buf(),
            tmp,
            writer: BufWriter::new(file),
            committed: false,
        })
    }

    /// The buffered writer of the temporary file.
    pub fn writer(&mut self) -> &mut BufWriter<File> {
        &mut self.writer
    }

    /// Flushes and syncs the temporary file and renames it to the destination.
    pub fn commit(mut self) -> io::Result<()> {
        self.writer.flush()?;
        self.writer.get_ref().sync_all()?;
        fs::rename(&self.tmp, &self.dest)?;
        self.committed = true;
        Ok(())
    }
}

impl Drop for OutputFile {
    fn drop(&mut self) {
        if !self.committed {
            let _ = fs::remove_file(&self.tmp);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dir(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("pingrip-output-{name}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&d);
        fs::create_dir_all(&d).unwrap();
        d
    }

    fn entries(d: &Path) -> Vec<String> {
        let mut v: Vec<String> = fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn commit_renames_into_place() {
        let d = dir("commit");
        let dest = d.join("out.json");
        let mut f = OutputFile::create(&dest).unwrap();
        f.writer().write_all(b"{}\n").unwrap();
        f.commit().unwrap();
        assert_eq!(fs::read_to_string(&dest).unwrap(), "{}\n");
        assert_eq!(entries(&d), ["out.json"]);
    }

    #[test]
    fn dropped_before_commit_leaves_nothing_and_keeps_the_old_file() {
        let d = dir("drop");
        let dest = d.join("out.json");
        fs::write(&dest, "old").unwrap();
        let mut f = OutputFile::create(&dest).unwrap();
        f.writer().write_all(b"half").unwrap();
        drop(f);
        assert_eq!(fs::read_to_string(&dest).unwrap(), "old");
        assert_eq!(entries(&d), ["out.json"]);
    }
}

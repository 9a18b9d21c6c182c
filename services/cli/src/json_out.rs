//! `--json FILE|-` of every subcommand: the JSON to a file that appears whole or not at
//! all, or to stdout with the human text moved to stderr so stdout stays valid JSON.

use std::io::{self, BufWriter, Write};
use std::path::Path;

use anyhow::Context;

use crate::output_file::OutputFile;

/// Where `--json` goes.
#[derive(Debug)]
pub enum JsonOut {
    /// `--json -`.
    Stdout,
    /// `--json FILE`: the file and its name as given.
    File(OutputFile, String),
}

impl JsonOut {
    /// Opens the target of `--json` (creating the file now, so that a bad path fails
    /// before any long computation).
    pub fn open(flag: Option<&Path>) -> anyhow::Result<Option<JsonOut>> {
        Ok(match flag {
            None => None,
            Some(p) if p == Path::new("-") => Some(JsonOut::Stdout),
            Some(p) => {
                let f = OutputFile::create(p)
                    .with_context(|| format!("--json {}: cannot create the file", p.display()))?;
                Some(JsonOut::File(f, p.display().to_string()))
            }
        })
    }
}

/// Writes the human `text` and, when asked, the JSON document: the text to `out`, or to
/// `err` when the JSON goes to stdout. After a JSON file, a `json:` line names it
/// (`what` says what it holds).
pub fn emit(
    json: Option<JsonOut>,
    out: &mut dyn Write,
    err: &mut dyn Write,
    what: &str,
    write_json: impl FnOnce(&mut dyn Write) -> io::Result<()>,
    text: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> anyhow::Result<()> {
    match json {
        None => text(out).context("writing the summary")?,
        Some(JsonOut::Stdout) => {
            let mut w = BufWriter::new(&mut *out);
            write_json(&mut w)
                .and_then(|()| w.flush())
                .context("writing the JSON to stdout")?;
            drop(w);
            text(err).context("writing the summary")?;
        }
        Some(JsonOut::File(mut file, name)) => {
            write_json(file.writer())
                .and_then(|()| file.commit())
                .with_context(|| format!("--json {name}: writing the file"))?;
            text(out).context("writing the summary")?;
            writeln!(out, "json:    {name} ({what})").context("writing the summary")?;
        }
    }
    Ok(())
}

/// Serialises `doc` and a final newline to `out`.
pub fn write_doc(doc: &impl serde::Serialize, mut out: &mut dyn Write) -> io::Result<()> {
    serde_json::to_writer(&mut out, doc).map_err(io::Error::from)?;
    out.write_all(b"\n")?;
    out.flush()
}

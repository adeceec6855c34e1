//! Output sets: the files one run writes into its `--out` folder, read together.
//!
//! A set is opened before any computation (the folder is checked writable and locked against a
//! second writer) and finished after its last file: `manifest.json` (case, case hash, program
//! version, `complete`, every file with its size and SHA-256) is written last and removed first,
//! so a folder without it holds no complete run. A hidden journal lists each file as it is
//! written, so the next run in the folder knows a killed run's files; an earlier run's files
//! are replaced only on request (`--force`), or kept point by point (`sweep --resume`).

use sha2::{Digest, Sha256};
use std::collections::BTreeSet;
use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The manifest's file name.
pub const MANIFEST: &str = "manifest.json";
/// Lists the files of the run in progress, one relative path per line.
const JOURNAL: &str = ".portdamp-journal";
/// Held with an advisory lock (`flock`) while a run writes; the kernel drops it when the
/// process dies, so a killed run leaves no stale lock.
const LOCK: &str = ".portdamp.lock";
/// Names a run of a portdamp version before manifests would leave at the top of its folder.
const LEGACY_NAMES: &[&str] = &[
    "damping.csv",
    "damping.json",
    "summary.json",
    "frf.csv",
    "oscillate.json",
    "map.json",
    "verify.json",
    "report.md",
    "mesh.vtu",
];

/// What to do with an earlier run's files in the folder.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Existing {
    /// Refuse to run (the default).
    Refuse,
    /// Remove them before writing (`--force`).
    Replace,
    /// Keep them; the run adopts what it can reuse and removes the rest at the end (`--resume`).
    Resume,
}

/// Why an output folder cannot be written, or a set read.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// The folder cannot be created or written.
    #[error("--out = {dir}: cannot write there ({reason}); give a writable directory")]
    NotWritable { dir: String, reason: String },
    /// Another process holds the folder's lock.
    #[error(
        "--out = {dir}: another portdamp run is writing into it now ({LOCK} is locked); \
         wait for it to finish or give another --out"
    )]
    Busy { dir: String },
    /// The folder holds an earlier run and the command was not told what to do with it.
    #[error(
        "--out = {dir}: holds the files of an earlier run ({what}); give --force to replace them{hint}, \
         or another --out"
    )]
    EarlierRun {
        dir: String,
        what: String,
        hint: &'static str,
    },
    /// The folder holds files of a run's names that no manifest or journal lists.
    #[error(
        "--out = {dir}: holds {files}, which no portdamp manifest or journal lists (your own \
         files, or a run from before manifests); --force removes only a listed run's files, so \
         move them or give another --out"
    )]
    Unlisted { dir: String, files: String },
    /// The output folder holds one of the run's inputs.
    #[error(
        "--out = {dir}: holds the input {key} = {input}; a run's folder holds only the run's own \
         files (--force clears them), so give another --out"
    )]
    HoldsInput {
        dir: String,
        key: String,
        input: String,
    },
    /// A set a command reads is incomplete, mixed or damaged.
    #[error("{key} = {path}: {problem}")]
    BrokenSet {
        key: String,
        path: String,
        problem: String,
    },
}

/// One file of a set.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct FileEntry {
    /// Path relative to the set's folder, `/`-separated.
    pub name: String,
    /// Size, bytes.
    pub bytes: u64,
    /// SHA-256 of the contents, lower-case hex.
    pub sha256: String,
}

/// `manifest.json`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Manifest {
    /// The subcommand that wrote the set.
    pub command: String,
    /// The case's (or model's) name.
    pub case_name: String,
    /// SHA-256 of the case (or model) file's bytes.
    pub case_sha256: String,
    /// portdamp's version.
    pub version: String,
    /// True: every file below was written and the run finished.
    pub complete: bool,
    /// Every file of the run but the manifest, by name.
    pub files: Vec<FileEntry>,
}

impl Manifest {
    /// The entry of `name`, if the set holds it.
    pub fn file(&self, name: &str) -> Option<&FileEntry> {
        self.files.iter().find(|f| f.name == name)
    }
}

/// The sets open in this process: where write_atomic records each file it writes.
static OPEN: Mutex<Vec<Registry>> = Mutex::new(Vec::new());

struct Registry {
    id: u64,
    dir: PathBuf,
    files: BTreeSet<String>,
    /// Every name the journal holds: the files written and those being written.
    journaled: BTreeSet<String>,
    journal: File,
}

/// An open output set; finish it with [`RunSet::finish`], or drop it to leave the run marked
/// incomplete.
pub struct RunSet {
    id: u64,
    dir: PathBuf,
    command: String,
    case_name: String,
    case_sha256: String,
    /// Files of the earlier run found on opening (kept only with `Existing::Resume`).
    previous: BTreeSet<String>,
    _lock: File,
}

/// SHA-256 of `bytes`, lower-case hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// SHA-256 of a file's contents, and its size.
pub(crate) fn hash_file(path: &Path) -> std::io::Result<(String, u64)> {
    let mut hasher = Sha256::new();
    let mut file = File::open(path)?;
    let bytes = std::io::copy(&mut file, &mut hasher)?;
    let digest = hasher.finalize();
    Ok((digest.iter().map(|b| format!("{b:02x}")).collect(), bytes))
}

fn shown(dir: &Path) -> String {
    dir.display().to_string()
}

/// The lines of a journal, or nothing.
fn read_journal(dir: &Path) -> BTreeSet<String> {
    std::fs::read_to_string(dir.join(JOURNAL))
        .map(|t| {
            t.lines()
                .filter(|l| !l.is_empty())
                .map(str::to_string)
                .collect()
        })
        .unwrap_or_default()
}

/// A name of this run's own making: relative, no `..`, not hidden at the top.
fn safe_name(name: &str) -> bool {
    !name.is_empty()
        && !name.starts_with('/')
        && name
            .split('/')
            .all(|c| !c.is_empty() && c != "." && c != "..")
}

impl RunSet {
    /// Opens the set of `command` on `case_name` (whose file holds `case_bytes`) in `dir`:
    /// creates and probes the folder, takes its lock, removes stale temporary files and deals
    /// with an earlier run's files as `existing` says.
    pub fn open(
        dir: &Path,
        command: &str,
        case_name: &str,
        case_bytes: &[u8],
        existing: Existing,
    ) -> Result<RunSet, OutputError> {
        let not_writable = |e: std::io::Error| OutputError::NotWritable {
            dir: shown(dir),
            reason: e.to_string(),
        };
        std::fs::create_dir_all(dir).map_err(not_writable)?;
        let canonical = dir.canonicalize().map_err(not_writable)?;
        let lock = std::fs::OpenOptions::new()
            .create(true)
            .truncate(false)
            .write(true)
            .open(canonical.join(LOCK))
            .map_err(not_writable)?;
        match lock.try_lock() {
            Ok(()) => {}
            Err(std::fs::TryLockError::WouldBlock) => {
                return Err(OutputError::Busy { dir: shown(dir) })
            }
            Err(std::fs::TryLockError::Error(e)) => return Err(not_writable(e)),
        }
        let manifest = read_manifest(&canonical);
        let journal = read_journal(&canonical);
        let has_journal = canonical.join(JOURNAL).exists();
        let mut previous = journal;
        if let Some(Ok(m)) = &manifest {
            previous.extend(m.files.iter().map(|f| f.name.clone()));
        }
        // Files with the names a run writes that no manifest or journal lists are not a run's to
        // remove (a user's own damping.csv or report.md, or a run from before manifests):
        // refused whatever `existing` says, since this run would write over them.
        if manifest.is_none() && !has_journal {
            let unlisted: Vec<&str> = LEGACY_NAMES
                .iter()
                .copied()
                .filter(|n| canonical.join(n).is_file())
                .collect();
            if !unlisted.is_empty() {
                return Err(OutputError::Unlisted {
                    dir: shown(dir),
                    files: unlisted.join(", "),
                });
            }
        }
        previous.retain(|n| safe_name(n));
        let earlier = manifest.is_some() || !previous.is_empty();
        // --resume continues a sweep of the same case; any other earlier run is refused as
        // without it (resuming would keep none of its points and remove them all).
        let other_case = matches!(&manifest, Some(Ok(m)) if m.case_name != case_name);
        let existing = match (&manifest, existing) {
            (Some(Ok(m)), Existing::Resume) if m.command != command || other_case => {
                Existing::Refuse
            }
            _ => existing,
        };
        if earlier && existing == Existing::Refuse {
            let what = match &manifest {
                Some(Ok(m)) => format!(
                    "{} of case {:?}, {}",
                    m.command,
                    m.case_name,
                    if m.complete { "complete" } else { "incomplete" }
                ),
                Some(Err(_)) => "an unreadable manifest.json".to_string(),
                // Without a manifest only a journal makes an earlier run (unlisted files are
                // refused above).
                None => "an unfinished run: killed or failed before its manifest.json".to_string(),
            };
            return Err(OutputError::EarlierRun {
                dir: shown(dir),
                what,
                hint: match &manifest {
                    Some(Ok(m)) if m.command != "sweep" && command == "sweep" => {
                        " (--resume continues only a sweep)"
                    }
                    Some(Ok(_)) if other_case && command == "sweep" => {
                        " (--resume continues only a sweep of the same case)"
                    }
                    _ if command == "sweep" => " (or --resume to keep the points already solved)",
                    _ => "",
                },
            });
        }
        remove_temporaries(&canonical, &previous);
        // From here the folder holds no complete set until this run finishes.
        let journal_text: String = previous.iter().map(|n| format!("{n}\n")).collect();
        let io = |e: std::io::Error| not_writable(e);
        std::fs::write(canonical.join(JOURNAL), journal_text).map_err(io)?;
        match std::fs::remove_file(canonical.join(MANIFEST)) {
            Ok(()) => {}
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => return Err(io(e)),
        }
        if existing == Existing::Replace {
            remove_files(&canonical, &previous).map_err(io)?;
            previous.clear();
            std::fs::write(canonical.join(JOURNAL), "").map_err(io)?;
        }
        let journal = std::fs::OpenOptions::new()
            .append(true)
            .open(canonical.join(JOURNAL))
            .map_err(io)?;
        static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
        let id = NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        OPEN.lock().expect("set registry").push(Registry {
            id,
            dir: canonical.clone(),
            files: BTreeSet::new(),
            journaled: BTreeSet::new(),
            journal,
        });
        Ok(RunSet {
            id,
            dir: canonical,
            command: command.to_string(),
            case_name: case_name.to_string(),
            case_sha256: sha256_hex(case_bytes),
            previous,
            _lock: lock,
        })
    }

    /// The set's folder (canonical).
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The earlier run's files found on opening with `Existing::Resume`.
    pub fn previous(&self) -> &BTreeSet<String> {
        &self.previous
    }

    /// True when the earlier run listed file `name` and it still has the SHA-256 `sha` it was
    /// written with: a file `--resume` may keep.
    pub fn still_whole(&self, name: &str, sha: &str) -> bool {
        self.previous.contains(name)
            && hash_file(&self.dir.join(name)).is_ok_and(|(now, _)| now == sha)
    }

    /// Says on stderr how many of a study's `total` points `--resume` kept.
    pub fn say_resumed(kept: usize, total: usize) {
        eprintln!(
            "resume: {kept} of {total} point(s) kept from the earlier run, {} to solve",
            total - kept
        );
    }

    /// Keeps an earlier run's file `name` as a file of this run (`--resume`), untouched.
    pub fn adopt(&self, name: &str) {
        let path = self.dir.join(name);
        record_in(&path, Some(self.id), Record::Written);
    }

    /// Writes the manifest: removes the earlier run's files this run did not write or adopt,
    /// hashes every file of the run and writes `manifest.json` last.
    pub fn finish(self) -> anyhow::Result<Manifest> {
        self.complete()
    }

    /// [`RunSet::finish`] that keeps the set open and its folder locked: a sub-folder of a larger
    /// job (`run`) stays its job's until the job's own manifest is written.
    pub fn complete(&self) -> anyhow::Result<Manifest> {
        let files = {
            let open = OPEN.lock().expect("set registry");
            let r = open
                .iter()
                .find(|r| r.id == self.id)
                .expect("an open set is registered");
            r.files.clone()
        };
        let stale: BTreeSet<String> = self.previous.difference(&files).cloned().collect();
        remove_files(&self.dir, &stale)?;
        let mut entries = Vec::new();
        for name in files.iter().filter(|n| n.as_str() != MANIFEST) {
            let (sha256, bytes) = hash_file(&self.dir.join(name))
                .map_err(|e| anyhow::anyhow!("hashing {name} for {MANIFEST}: {e}"))?;
            entries.push(FileEntry {
                name: name.clone(),
                bytes,
                sha256,
            });
        }
        let manifest = Manifest {
            command: self.command.clone(),
            case_name: self.case_name.clone(),
            case_sha256: self.case_sha256.clone(),
            version: env!("CARGO_PKG_VERSION").to_string(),
            complete: true,
            files: entries,
        };
        super::write_json(&self.dir.join(MANIFEST), &manifest)?;
        let _ = std::fs::remove_file(self.dir.join(JOURNAL));
        Ok(manifest)
    }
}

impl Drop for RunSet {
    fn drop(&mut self) {
        OPEN.lock()
            .expect("set registry")
            .retain(|r| r.id != self.id);
    }
}

/// On an interrupt (Ctrl-C, SIGTERM): removes the temporary files of every open set, leaving its
/// journal (so the next run in the folder knows the files) and no manifest (so no reader takes
/// the folder for a complete set). A `kill -9` cannot be caught; the next run cleans up then.
pub fn abandon_open_sets() {
    // try_lock: the interrupted thread may hold the registry; its folders are cleaned next run.
    if let Ok(open) = OPEN.try_lock() {
        for r in open.iter() {
            remove_temporaries(&r.dir, &r.journaled);
        }
    }
}

/// Records a file just written at `path` in every open set whose folder holds it (or only in
/// set `only`), in memory and in the set's journal.
pub(crate) fn record(path: &Path) {
    record_in(path, None, Record::Written);
}

/// Journals `path` before its temporary is created, so that a run killed while writing it
/// leaves a journal naming its folder, where the next run looks for the temporary.
pub(crate) fn record_intent(path: &Path) {
    record_in(path, None, Record::Intent);
}

/// What [`record_in`] records.
#[derive(Clone, Copy, PartialEq)]
enum Record {
    /// A file about to be written: journaled only.
    Intent,
    /// A file of the set.
    Written,
}

fn record_in(path: &Path, only: Option<u64>, what: Record) {
    let (Some(parent), Some(name)) = (path.parent(), path.file_name()) else {
        return;
    };
    let parent = if parent.as_os_str().is_empty() {
        Path::new(".")
    } else {
        parent
    };
    let Ok(parent) = parent.canonicalize() else {
        return;
    };
    let full = parent.join(name);
    let mut open = OPEN.lock().expect("set registry");
    for r in open.iter_mut().filter(|r| only.is_none_or(|id| id == r.id)) {
        let Ok(rel) = full.strip_prefix(&r.dir) else {
            continue;
        };
        let rel: Vec<String> = rel
            .components()
            .map(|c| c.as_os_str().to_string_lossy().into_owned())
            .collect();
        let rel = rel.join("/");
        if rel == JOURNAL || rel == LOCK {
            continue;
        }
        if what == Record::Written {
            r.files.insert(rel.clone());
        }
        if r.journaled.insert(rel.clone()) {
            // The journal is a crash record: a failed append only loses the clean-up of this
            // file after a kill, never a result.
            let _ = writeln!(r.journal, "{rel}");
        }
    }
}

/// The manifest of `dir`: None when there is none, Err when it does not parse.
fn read_manifest(dir: &Path) -> Option<Result<Manifest, String>> {
    let text = std::fs::read_to_string(dir.join(MANIFEST)).ok()?;
    Some(serde_json::from_str(&text).map_err(|e| e.to_string()))
}

/// Removes `names` (relative to `dir`) and then the sub-folders they leave empty.
fn remove_files(dir: &Path, names: &BTreeSet<String>) -> std::io::Result<()> {
    let mut parents = BTreeSet::new();
    for name in names.iter().filter(|n| safe_name(n)) {
        let path = dir.join(name);
        match std::fs::remove_file(&path) {
            Ok(()) => {}
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => return Err(e),
        }
        let mut p = path.parent();
        while let Some(d) = p.filter(|d| d.starts_with(dir) && *d != dir) {
            parents.insert(d.to_path_buf());
            p = d.parent();
        }
    }
    // Deepest first; a folder that still holds anything (a user's file) stays.
    for d in parents.iter().rev() {
        let _ = std::fs::remove_dir(d);
    }
    Ok(())
}

/// True for the name of a temporary file of an atomic write (`.NAME.tmp-...`).
pub(crate) fn is_temporary(name: &str) -> bool {
    name.starts_with('.') && name.contains(".tmp-")
}

/// Removes the temporary files a killed writer left in `dir` and in the sub-folders the earlier
/// run's files lie in (`previous`), skipping any sub-folder another run holds locked (a set of its
/// own being written now). No other folder is walked: `--out .` must not sweep a home directory.
fn remove_temporaries(dir: &Path, previous: &BTreeSet<String>) {
    let mut dirs: BTreeSet<PathBuf> = BTreeSet::from([dir.to_path_buf()]);
    for name in previous {
        let mut p = dir.join(name);
        while let Some(parent) = p.parent().map(Path::to_path_buf) {
            if !parent.starts_with(dir) || parent == dir {
                break;
            }
            dirs.insert(parent.clone());
            p = parent;
        }
    }
    for d in dirs {
        if d != dir && locked_by_another(&d) {
            continue;
        }
        let Ok(entries) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in entries.flatten() {
            if e.file_type().is_ok_and(|k| k.is_file())
                && is_temporary(&e.file_name().to_string_lossy())
            {
                let _ = std::fs::remove_file(e.path());
            }
        }
    }
}

/// True when `dir`'s lock is held by another open file (another run, or a set of this process).
fn locked_by_another(dir: &Path) -> bool {
    File::open(dir.join(LOCK))
        .map(|f| matches!(f.try_lock(), Err(std::fs::TryLockError::WouldBlock)))
        .unwrap_or(false)
}

/// Checks that `file` (read under `key`) belongs to a complete set: the manifest of its folder
/// lists it with the same hash. Returns the manifest, or None for a file alone in a folder no
/// portdamp run wrote (a hand-made table), which the caller may accept.
pub fn check_member(key: &str, file: &Path) -> Result<Option<Manifest>, OutputError> {
    let dir = match file.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let name = file
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let broken = |problem: String| OutputError::BrokenSet {
        key: key.to_string(),
        path: file.display().to_string(),
        problem,
    };
    let manifest = match read_manifest(dir) {
        Some(Ok(m)) => m,
        Some(Err(e)) => {
            return Err(broken(format!(
                "its folder's {MANIFEST} does not parse ({e})"
            )))
        }
        None => {
            let busy = File::open(dir.join(LOCK))
                .map(|f| matches!(f.try_lock(), Err(std::fs::TryLockError::WouldBlock)))
                .unwrap_or(false);
            if busy {
                return Err(broken(
                    "a portdamp run is writing its folder now; wait for it to finish".to_string(),
                ));
            }
            // A folder a portdamp run wrote (its lock or journal, or the names a run leaves)
            // must have its manifest; only a table alone elsewhere is hand-made.
            if dir.join(JOURNAL).exists()
                || dir.join(LOCK).exists()
                || LEGACY_NAMES
                    .iter()
                    .any(|n| *n != name && dir.join(n).is_file())
            {
                return Err(broken(format!(
                    "its folder has no {MANIFEST}: the run that wrote it did not finish \
                     (killed, failed, or written before manifests); run it again"
                )));
            }
            return Ok(None);
        }
    };
    if !manifest.complete {
        return Err(broken(format!("{MANIFEST} marks its run incomplete")));
    }
    if manifest.file(&name).is_none() {
        return Err(broken(format!(
            "not a file of the run in its folder ({MANIFEST} of {} {:?} does not list it)",
            manifest.command, manifest.case_name
        )));
    }
    // The whole set, not only the file named: a reader also reads its neighbours (damping.json
    // beside damping.csv), and a set with any file changed or gone is not the run's.
    for f in &manifest.files {
        let changed = match hash_file(&dir.join(&f.name)) {
            Ok((sha256, _)) => sha256 != f.sha256,
            Err(_) => true,
        };
        if changed {
            return Err(broken(format!(
                "its set has changed since its run wrote it ({} differs from {MANIFEST} or is \
                 gone); run it again",
                f.name
            )));
        }
    }
    Ok(Some(manifest))
}

/// Refuses an `--out` that holds an input of the run (`key` = `input`): opening the set would
/// remove (`--force`) or lock the files the run is about to read.
pub fn refuse_input_inside(out: &Path, key: &str, input: &Path) -> Result<(), OutputError> {
    let (Ok(out_dir), Some(Ok(input_dir))) = (
        out.canonicalize(),
        input
            .parent()
            .map(|p| {
                if p.as_os_str().is_empty() {
                    Path::new(".")
                } else {
                    p
                }
            })
            .map(Path::canonicalize),
    ) else {
        return Ok(());
    };
    if input_dir.starts_with(&out_dir) {
        return Err(OutputError::HoldsInput {
            dir: shown(out),
            key: key.to_string(),
            input: input.display().to_string(),
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_being_written_in_a_new_sub_folder_is_cleaned_up_after_a_kill() {
        let dir =
            std::env::temp_dir().join(format!("portdamp-runset-{}-intent", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let set = RunSet::open(&dir, "oscillate", "t", b"case", Existing::Refuse).unwrap();
        // write_atomic journals the file after creating its folder, before its temporary.
        let sub = dir.canonicalize().unwrap().join("points/f40");
        std::fs::create_dir_all(&sub).unwrap();
        record_intent(&sub.join("history.csv"));
        let journal = std::fs::read_to_string(dir.join(JOURNAL)).unwrap();
        assert!(
            journal.lines().any(|l| l == "points/f40/history.csv"),
            "{journal}"
        );
        // Killed (kill -9) with the temporary half written: the next run's opening removes it.
        let tmp = sub.join(".history.csv.tmp-1-1");
        std::fs::write(&tmp, "half").unwrap();
        drop(set);
        let _again = RunSet::open(&dir, "oscillate", "t", b"case", Existing::Replace).unwrap();
        assert!(!tmp.exists(), "the temporary survived");
        let _ = std::fs::remove_dir_all(&dir);
    }
}

//! The trajectory observer: copies each selected frame into a recycled buffer and hands it to a
//! writer thread through a bounded channel (so the simulation waits only when the disk cannot
//! keep up, and memory stays at a few frames). At a checkpoint the writer flushes and reports
//! each file's length; a resumed run cuts its files back to those lengths (or copies that much
//! from the interrupted run's directory) and appends, so the files end byte for byte alike.

use super::format::{self, FrameCopy, Layout};
use super::select::Selection;
use crate::observer::{Frame, Observer};
use crate::physics::effects::Schedule;
use crate::scene::model::Scene;
use crate::stats::phase::Phases;
use serde::{Deserialize, Serialize};
use std::fs::File;
use std::io::{self, BufWriter, Read, Seek, SeekFrom, Write};
use std::path::Path;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, Receiver, Sender, SyncSender};
use std::thread::JoinHandle;

/// Frames in flight between the simulation and the writer (the bound on the buffer).
const FRAMES_IN_FLIGHT: usize = 4;

/// Buffer of each file's writer, in bytes.
const WRITE_BUFFER: usize = 1 << 20;

/// The extended XYZ file of a run directory.
pub const XYZ_FILE: &str = "trajectory.xyz";

/// The LAMMPS dump of a run directory.
pub const LAMMPS_FILE: &str = "trajectory.lammpstrj";

/// A trajectory's place in its files at a checkpoint.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct SavedTrajectory {
    /// Frames written.
    pub frames: u64,
    /// Bytes of each file (xyz, then the LAMMPS dump if written).
    pub bytes: Vec<u64>,
}

/// What the trajectory of a finished (or interrupted) run holds.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrajectorySummary {
    /// Frames written.
    pub frames: u64,
    /// The files, relative to the run directory.
    pub files: Vec<String>,
    /// Bytes of each file.
    pub bytes: Vec<u64>,
}

enum Message {
    Frame(FrameCopy),
    /// Flush, and answer with each file's length.
    Sync(Sender<io::Result<Vec<u64>>>),
}

/// The trajectory observer of one run.
pub struct Recorder {
    selection: Selection,
    phases: Phases,
    schedule: Schedule,
    files: Vec<&'static str>,
    frames: u64,
    to_writer: Option<SyncSender<Message>>,
    recycled: Receiver<FrameCopy>,
    failed: Arc<AtomicBool>,
    writer: Option<JoinHandle<io::Result<()>>>,
}

/// Appends one frame's text in a file's format.
type Formatter = fn(&mut Vec<u8>, &Layout, &FrameCopy);

/// The files `scene` asks for, each with its format.
fn files_of(scene: &Scene) -> Vec<(&'static str, Formatter)> {
    let mut files: Vec<(&'static str, Formatter)> = vec![(XYZ_FILE, format::xyz)];
    if scene.output.lammps_dump {
        files.push((LAMMPS_FILE, format::lammps));
    }
    files
}

/// Opens `name` in `dir` for appending after `mark` bytes: fresh (mark None), cut back to the
/// mark, or, when the interrupted run lives in another directory `from`, its first `mark`
/// bytes copied (the interrupted run's files stay as they are).
fn open_at(dir: &Path, name: &str, mark: Option<(u64, &Path)>) -> io::Result<File> {
    let path = dir.join(name);
    let Some((bytes, from)) = mark else { return File::create_new(&path) };
    let context = |e: io::Error, p: &Path| io::Error::new(e.kind(), format!("{}: {e}", p.display()));
    let source = from.join(name);
    let mut file = if source == path {
        File::options().write(true).open(&path).map_err(|e| context(e, &path))?
    } else {
        let mut out = File::create_new(&path).map_err(|e| context(e, &path))?;
        let copied = io::copy(&mut File::open(&source).map_err(|e| context(e, &source))?.take(bytes), &mut out)?;
        if copied < bytes {
            return Err(io::Error::other(format!(
                "{}: {copied} bytes, the checkpoint expects {bytes}",
                source.display()
            )));
        }
        out
    };
    let length = file.metadata()?.len();
    if length < bytes {
        return Err(io::Error::other(format!(
            "{}: {length} bytes, the checkpoint expects at least {bytes}: the trajectory was cut short",
            path.display()
        )));
    }
    file.set_len(bytes)?;
    file.seek(SeekFrom::End(0))?;
    Ok(file)
}

impl Recorder {
    /// Starts the trajectory of `scene` in `dir` (None when the scene asks for none), fresh or
    /// continuing `resume` (its saved place and the directory of the interrupted run).
    pub fn start(scene: &Scene, dir: &Path, resume: Option<(&SavedTrajectory, &Path)>) -> io::Result<Option<Recorder>> {
        let selection = Selection::of(scene);
        if !selection.is_on() {
            return Ok(None);
        }
        let files = files_of(scene);
        let mut outputs = Vec::with_capacity(files.len());
        for (k, &(name, formatter)) in files.iter().enumerate() {
            let mark = match resume {
                Some((saved, from)) => Some((
                    *saved.bytes.get(k).ok_or_else(|| io::Error::other("the checkpoint's trajectory lacks a file"))?,
                    from,
                )),
                None => None,
            };
            let file = open_at(dir, name, mark)?;
            outputs.push((formatter, BufWriter::with_capacity(WRITE_BUFFER, file), mark.map_or(0, |m| m.0)));
        }
        let (to_writer, inbox) = mpsc::sync_channel(FRAMES_IN_FLIGHT);
        let (give_back, recycled) = mpsc::channel();
        let failed = Arc::new(AtomicBool::new(false));
        let layout = Layout::of(scene);
        let flag = Arc::clone(&failed);
        let writer = std::thread::Builder::new().name("trajectory".into()).spawn(move || {
            let result = write_frames(&layout, outputs, &inbox, &give_back);
            if result.is_err() {
                flag.store(true, Ordering::Relaxed);
            }
            result
        })?;
        let sampling = &scene.sampling;
        let schedule = Schedule::of(scene);
        Ok(Some(Recorder {
            selection,
            phases: Phases::new(schedule.frame_spacing, sampling.frames_per_period as usize, sampling.period_cycles),
            schedule,
            files: files.iter().map(|&(name, _)| name).collect(),
            frames: resume.map_or(0, |(saved, _)| saved.frames),
            to_writer: Some(to_writer),
            recycled,
            failed,
            writer: Some(writer),
        }))
    }

    /// A flag that turns true when the writer has failed (the run should pause and report).
    pub fn failure_flag(&self) -> Arc<AtomicBool> {
        Arc::clone(&self.failed)
    }

    /// The writer's error, after it stopped.
    fn writer_error(&mut self) -> io::Error {
        self.to_writer = None;
        match self.writer.take().map(JoinHandle::join) {
            Some(Ok(Err(e))) => e,
            Some(Err(_)) => io::Error::other("the trajectory writer panicked"),
            _ => io::Error::other("the trajectory writer stopped"),
        }
    }

    /// Flushes everything written so far and returns the place to resume from.
    pub fn sync(&mut self) -> io::Result<SavedTrajectory> {
        let (reply, answer) = mpsc::channel();
        let sent = self.to_writer.as_ref().is_some_and(|w| w.send(Message::Sync(reply)).is_ok());
        match sent.then(|| answer.recv()) {
            Some(Ok(Ok(bytes))) => Ok(SavedTrajectory { frames: self.frames, bytes }),
            Some(Ok(Err(e))) => Err(e),
            _ => Err(self.writer_error()),
        }
    }

    /// Flushes and closes the files; what they hold.
    pub fn finish(mut self) -> io::Result<TrajectorySummary> {
        let saved = self.sync()?;
        self.to_writer = None;
        if let Some(Err(e)) = self.writer.take().map(|w| w.join().unwrap_or_else(|_| Err(io::Error::other("panicked"))))
        {
            return Err(e);
        }
        Ok(TrajectorySummary {
            frames: saved.frames,
            files: self.files.iter().map(|f| f.to_string()).collect(),
            bytes: saved.bytes,
        })
    }
}

impl Observer for Recorder {
    fn frame(&mut self, frame: &Frame<'_>) {
        let index = ((frame.time - self.schedule.first_frame) / self.schedule.frame_spacing).round().max(0.0) as u64;
        let phase = self.phases.index(frame.time);
        if !self.selection.takes(index, frame.time, phase) {
            return;
        }
        let Some(to_writer) = &self.to_writer else { return };
        let mut copy = self.recycled.try_recv().unwrap_or_default();
        copy.index = index;
        copy.time = frame.time;
        copy.phase = (phase, self.phases.phase_pi(phase));
        copy.plate = (frame.plate_height, frame.plate_velocity);
        frame.copy_disks_into(&mut copy.positions, &mut copy.velocities, &mut copy.spins);
        if to_writer.send(Message::Frame(copy)).is_ok() {
            self.frames += 1;
        } else {
            self.failed.store(true, Ordering::Relaxed);
        }
    }
}

/// The writer thread: formats each frame into every file, recycles the frame, answers syncs.
fn write_frames(
    layout: &Layout,
    mut outputs: Vec<(Formatter, BufWriter<File>, u64)>,
    inbox: &Receiver<Message>,
    give_back: &Sender<FrameCopy>,
) -> io::Result<()> {
    let mut text = Vec::with_capacity(1 << 20);
    for message in inbox {
        match message {
            Message::Frame(frame) => {
                for (formatter, out, bytes) in &mut outputs {
                    text.clear();
                    formatter(&mut text, layout, &frame);
                    out.write_all(&text)?;
                    *bytes += text.len() as u64;
                }
                let _ = give_back.send(frame);
            }
            Message::Sync(reply) => {
                let flushed = outputs.iter_mut().try_for_each(|(_, out, _)| {
                    out.flush()?;
                    out.get_ref().sync_data()
                });
                let answer = flushed.map(|()| outputs.iter().map(|(_, _, bytes)| *bytes).collect());
                let failed = answer.is_err();
                let _ = reply.send(answer);
                if failed {
                    return Err(io::Error::other("flushing the trajectory failed"));
                }
            }
        }
    }
    Ok(())
}

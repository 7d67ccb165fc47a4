//! The trajectory of a run in the formats it asks for: extended XYZ
//! (`trajectory.xyz`, [`super::xyz`]), a LAMMPS dump
//! (`trajectory.lammpstrj`, [`super::dump`]) and VTK files
//! (`vtu/NAME_STEP.vtu` and the collection `trajectory.pvd`, [`super::vtu`]).
//!
//! The xyz and the dump are streamed into temporary files that
//! [`Trajectory::finish`] renames into place, also after a run that failed
//! or was interrupted, so that what was computed is kept and no truncated
//! file is ever in place. Each `.vtu` frame is written whole under a
//! temporary name and renamed; the `.pvd` at the end lists the frames
//! written. Frames reuse their buffers.
//!
//! The time loop only copies each frame ([`Frame`]); a writer thread
//! ([`super::writer`]) formats and writes it. [`Trajectory::mark`],
//! [`Trajectory::resume`] and [`Trajectory::finish`] stop the thread first,
//! so they see every frame handed over written.

use std::io::{self, Read, Write};
use std::path::{Path, PathBuf};

use crate::engine::state::State;
use crate::model::{Model, TrajectoryFormat};

use super::atomic::{self, AtomicFile};
use super::dump::Dump;
use super::frame::Frame;
use super::images::Images;
use super::vtu::{self, Vtu};
use super::writer::{Sink, Worker};
use super::xyz::Xyz;

/// The trajectory files of one run.
pub struct Trajectory {
    /// The files, while no writer thread holds them.
    files: Option<Files>,
    /// The writer thread, holding the files, once a frame was written.
    worker: Option<Worker<Files>>,
    images: Images,
}

/// The writers and their files: what the writer thread owns.
struct Files {
    xyz: Option<(Xyz, AtomicFile)>,
    dump: Option<(Dump, AtomicFile)>,
    vtu: Option<VtuSeries>,
    /// Temporary files a killed run left, read by [`Trajectory::resume`],
    /// and the `.vtu` frames the run that wrote the checkpoint wrote after
    /// it: removed once this trajectory's files are in place (a frame this
    /// run wrote again under its name is kept).
    stale: Vec<PathBuf>,
}

struct VtuSeries {
    writer: Vtu,
    /// The `.vtu` folder.
    dir: PathBuf,
    /// The collection file.
    pvd: PathBuf,
    /// Scene name, the start of each file name.
    stem: String,
    /// Digits of the step in a file name.
    digits: usize,
    /// (time s, file name relative to the collection) of each frame.
    frames: Vec<(f64, String)>,
    /// The frame being written.
    buf: Vec<u8>,
    /// Its path.
    path: PathBuf,
}

/// Where a trajectory was at a checkpoint, to continue it seamlessly: the
/// bytes of each streamed file written so far (and the temporary file
/// holding them, in case the run was killed before it could rename it),
/// the `.vtu` frames written, and the image flags.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct TrajectoryMark {
    xyz: Option<Streamed>,
    dump: Option<Streamed>,
    vtu: Option<Vec<(f64, String)>>,
    images: Images,
}

/// A streamed file's length at a checkpoint.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
struct Streamed {
    /// Bytes written, flushed to the file.
    bytes: u64,
    /// The temporary file they are in.
    temp: PathBuf,
}

/// The file names, relative to the output folder.
pub const XYZ_FILE: &str = "trajectory.xyz";
/// The LAMMPS dump's file name.
pub const DUMP_FILE: &str = "trajectory.lammpstrj";
/// The VTK collection's file name.
pub const PVD_FILE: &str = "trajectory.pvd";
/// The folder of the `.vtu` frames.
pub const VTU_DIR: &str = "vtu";

impl Trajectory {
    /// Start the files of `formats` in `out`, for a run of `model` from
    /// `state` that can reach step `last` and writes about `frames` frames.
    pub fn create(
        model: &Model,
        state: &State,
        out: &Path,
        formats: &[TrajectoryFormat],
        last: u64,
        frames: usize,
    ) -> io::Result<Trajectory> {
        let has = |f| formats.contains(&f);
        let xyz = match has(TrajectoryFormat::Xyz) {
            true => Some((Xyz::new(model), AtomicFile::create(&out.join(XYZ_FILE))?)),
            false => None,
        };
        let dump = match has(TrajectoryFormat::Dump) {
            true => Some((Dump::new(model), AtomicFile::create(&out.join(DUMP_FILE))?)),
            false => None,
        };
        let vtu = match has(TrajectoryFormat::Vtu) {
            true => {
                let dir = out.join(VTU_DIR);
                std::fs::create_dir_all(&dir).map_err(|e| atomic::at(&dir, e))?;
                Some(VtuSeries {
                    writer: Vtu::new(model),
                    path: dir.clone(),
                    dir,
                    pvd: out.join(PVD_FILE),
                    stem: model.scene.name.clone(),
                    digits: last.max(1).to_string().len(),
                    frames: Vec::with_capacity(frames.min(1 << 16)),
                    buf: Vec::new(),
                })
            }
            false => None,
        };
        Ok(Trajectory {
            files: Some(Files {
                xyz,
                dump,
                vtu,
                stale: Vec::new(),
            }),
            worker: None,
            images: Images::new(&model.scene, &state.pos),
        })
    }

    /// Follow the particles through one step (the image flags); call it
    /// after every step.
    #[inline]
    pub fn step(&mut self, state: &State) {
        self.images.update(&state.pos);
    }

    /// Write the frame of `state` at `step` (`time` s) in every format: the
    /// state is copied and handed to the writer thread (started at the
    /// first frame). An error is a write of an earlier frame that failed.
    pub fn frame(&mut self, state: &State, step: u64, time: f64) -> io::Result<()> {
        if self.worker.is_none() {
            let files = self.files.take().ok_or_else(gone)?;
            self.worker = Some(Worker::start(files)?);
        }
        let w = self.worker.as_mut().ok_or_else(gone)?;
        let sent = !w.failed()
            && match w.buffer() {
                Some(mut f) => {
                    f.copy(state, &self.images, step, time);
                    w.send(f)
                }
                None => false,
            };
        if sent {
            return Ok(());
        }
        self.files()?;
        // The thread ended without an error: it panicked, which `files` said.
        Err(gone())
    }

    /// The files, the writer thread stopped with every frame written, or
    /// the error of a write.
    fn files(&mut self) -> io::Result<&mut Files> {
        if let Some(w) = self.worker.take() {
            let (files, result) = w.stop();
            self.files = files;
            result?;
        }
        self.files.as_mut().ok_or_else(gone)
    }

    /// Where the trajectory is now, for a checkpoint: the streamed files
    /// are flushed so that the bytes counted are in them.
    pub fn mark(&mut self) -> io::Result<TrajectoryMark> {
        let streamed = |f: &mut AtomicFile| -> io::Result<Streamed> {
            let w = f.writer();
            w.flush()?;
            let bytes = w.get_ref().metadata()?.len();
            Ok(Streamed {
                bytes,
                temp: f.temp().to_path_buf(),
            })
        };
        let at = |f: &AtomicFile, e: io::Error| atomic::at(f.target(), e);
        let images = self.images.clone();
        let files = self.files()?;
        Ok(TrajectoryMark {
            xyz: match &mut files.xyz {
                Some((_, f)) => Some(streamed(f).map_err(|e| at(f, e))?),
                None => None,
            },
            dump: match &mut files.dump {
                Some((_, f)) => Some(streamed(f).map_err(|e| at(f, e))?),
                None => None,
            },
            vtu: files.vtu.as_ref().map(|v| v.frames.clone()),
            images,
        })
    }

    /// Continue the trajectory a checkpoint marked: each streamed file
    /// starts with the bytes it had then, read from the file in place (the
    /// run that wrote the checkpoint went on and renamed it) or, if that is
    /// shorter, from the temporary file it left (it was killed).
    pub fn resume(&mut self, m: &TrajectoryMark) -> io::Result<()> {
        fn copy(
            f: &mut AtomicFile,
            s: Option<&Streamed>,
            stale: &mut Vec<PathBuf>,
        ) -> io::Result<u64> {
            let missing = |why: String| io::Error::new(io::ErrorKind::InvalidData, why);
            let Some(s) = s else {
                return Err(missing(format!(
                    "{}: the checkpoint was written by a run without this file",
                    f.target().display()
                )));
            };
            let long_enough = |p: &Path| std::fs::metadata(p).is_ok_and(|m| m.len() >= s.bytes);
            let source = if long_enough(f.target()) {
                f.target().to_path_buf()
            } else if long_enough(&s.temp) {
                stale.push(s.temp.clone());
                s.temp.clone()
            } else {
                return Err(missing(format!(
                    "{}: neither it nor {} holds the {} bytes written before the checkpoint",
                    f.target().display(),
                    s.temp.display(),
                    s.bytes
                )));
            };
            let file = std::fs::File::open(&source).map_err(|e| atomic::at(&source, e))?;
            let copied = io::copy(&mut file.take(s.bytes), f.writer())
                .map_err(|e| atomic::at(&source, e))?;
            if copied != s.bytes {
                return Err(missing(format!(
                    "{}: {copied} bytes read of {}",
                    source.display(),
                    s.bytes
                )));
            }
            Ok(copied)
        }
        let files = self.files()?;
        if let Some((_, f)) = &mut files.xyz {
            copy(f, m.xyz.as_ref(), &mut files.stale)?;
        }
        if let Some((w, f)) = &mut files.dump {
            if copy(f, m.dump.as_ref(), &mut files.stale)? > 0 {
                w.continued();
            }
        }
        if let Some(v) = &mut files.vtu {
            match &m.vtu {
                Some(frames) => {
                    v.frames.clone_from(frames);
                    // The frames of this scene in the folder that the
                    // checkpoint does not list came after it.
                    let prefix = format!("{}_", v.stem);
                    if let Ok(entries) = std::fs::read_dir(&v.dir) {
                        for e in entries.flatten() {
                            let name = e.file_name().to_string_lossy().into_owned();
                            let listed = frames
                                .iter()
                                .any(|(_, f)| *f == format!("{VTU_DIR}/{name}"));
                            if name.starts_with(&prefix) && name.ends_with(".vtu") && !listed {
                                files.stale.push(e.path());
                            }
                        }
                    }
                }
                None => {
                    return Err(io::Error::new(
                        io::ErrorKind::InvalidData,
                        format!(
                            "{}: the checkpoint was written by a run without VTK frames",
                            v.pvd.display()
                        ),
                    ))
                }
            }
        }
        self.images = m.images.clone();
        Ok(())
    }

    /// Put every file in place, once the writer thread has written every
    /// frame: the streamed ones renamed, the collection written. A write
    /// that failed is the error, and then no file is put in place (frames
    /// were lost).
    pub fn finish(mut self) -> io::Result<()> {
        self.files()?;
        self.files.take().ok_or_else(gone)?.commit()
    }
}

impl Drop for Trajectory {
    /// A trajectory dropped unfinished (a run whose outputs failed) stops
    /// its thread; the temporary files are removed with their writers.
    fn drop(&mut self) {
        if let Some(w) = self.worker.take() {
            let _ = w.stop();
        }
    }
}

/// The files are gone: the writer thread panicked with them.
fn gone() -> io::Error {
    io::Error::other("the trajectory writer thread panicked; the trajectory is lost")
}

impl Sink for Files {
    fn write(&mut self, frame: &Frame) -> io::Result<()> {
        if let Some((w, f)) = &mut self.xyz {
            w.write_frame(f.writer(), frame)
                .map_err(|e| atomic::at(f.target(), e))?;
        }
        if let Some((w, f)) = &mut self.dump {
            w.write_frame(f.writer(), frame)
                .map_err(|e| atomic::at(f.target(), e))?;
        }
        if let Some(v) = &mut self.vtu {
            v.writer.frame(&mut v.buf, frame);
            let name = format!("{}_{:0width$}.vtu", v.stem, frame.step, width = v.digits);
            v.path.clone_from(&v.dir);
            v.path.push(&name);
            atomic::write(&v.path, &v.buf)?;
            v.frames.push((frame.time, format!("{VTU_DIR}/{name}")));
        }
        Ok(())
    }
}

impl Files {
    fn commit(self) -> io::Result<()> {
        let mut first: io::Result<()> = Ok(());
        if let Some((_, f)) = self.xyz {
            first = first.and(f.commit());
        }
        if let Some((_, f)) = self.dump {
            let done = f.commit();
            first = first.and(done);
        }
        let mut written = Vec::new();
        if let Some(v) = self.vtu {
            let done = atomic::write(&v.pvd, &vtu::collection(&v.frames));
            first = first.and(done);
            written = v
                .frames
                .into_iter()
                .map(|(_, f)| v.dir.join(f.trim_start_matches(&format!("{VTU_DIR}/"))))
                .collect();
        }
        if first.is_ok() {
            for p in self.stale.iter().filter(|p| !written.contains(p)) {
                let _ = std::fs::remove_file(p);
            }
        }
        first
    }
}

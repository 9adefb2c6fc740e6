//! `trajectory.mcap`: the run as an MCAP file that Foxglove replays without set-up.
//!
//! Written with the `mcap` crate, JSON message encoding and the JSON schemas of Foxglove's
//! published message types (by name, so Foxglove's panels recognise them):
//!
//! | topic | schema | per sample | content |
//! |---|---|---|---|
//! | `/tf` | `foxglove.FrameTransform` | 5 | `world -> ned -> thorax -> {right_wing, left_wing, abdomen}` |
//! | `/butterfly` | `foxglove.SceneUpdate` | every [`BUTTERFLY_EVERY`]th | thorax and abdomen cylinders, wings as planform triangle meshes and outlines, frame-locked |
//! | `/path` | `foxglove.SceneUpdate` | every [`SCENE_EVERY`]th | the path flown since the previous scene sample, a line strip in `ned` with its own id |
//! | `/thorax` | `danaus.Thorax` (JSON) | 1 | position, velocity, acceleration, Euler angles |
//! | `/wings` | `danaus.Wings` (JSON) | 1 | wing angles (deg), abdomen pitch, downstroke flag |
//! | `/loads` | `danaus.Loads` (JSON) | 1 | aerodynamic and coupling forces, root moments, aerodynamic power, joint torques (61) and joint power |
//!
//! `world` is z-up (north-west-up, as Foxglove's 3D panel expects); `ned` is the paper's
//! F_I, turned half a turn about north.
//!
//! [`McapStream`] writes one sample at a time ([`McapStream::push`]) in time order, so
//! memory stays bounded whatever the length of the run: messages are typed structs
//! ([`messages`]) serialised into one reused buffer, and the flown path goes out as
//! incremental line segments (`/path` entity `path/<k>` joins the scene samples before
//! and at sample `k`; Foxglove keeps every segment, so the whole path is drawn). The
//! file's size and the time to write it are linear in the number of samples.

pub mod messages;
pub mod schemas;

use std::collections::BTreeMap;
use std::io::{Cursor, Seek, Write};
use std::path::{Path, PathBuf};

use danaus_lie::{Mat3, Vec3};
use danaus_morphology::Insect;
use serde::Serialize;

use crate::error::{Error, Result};
use crate::output::atomic::write_atomic;
use crate::trajectory::{Sample, Trajectory};
use messages::{
    AnglesDeg, Color, Cylinder, FrameTransform, Line, Loads, Pose, SceneEntity, SceneUpdate,
    Thorax, Time, Triangles, V3, Wings,
};

pub use schemas::{frame_transform_schema, scene_update_schema};

/// `e` and its chain of causes, `: `-separated: the mcap crate's I/O error reads "I/O error
/// from writing, or reading a compression stream" and keeps the operating system's cause
/// (e.g. "No space left on device") only as its source, which must not be dropped.
pub fn with_causes(e: &dyn std::error::Error) -> String {
    let mut text = e.to_string();
    let mut source = e.source();
    while let Some(s) = source {
        let more = s.to_string();
        if !text.contains(&more) {
            text.push_str(": ");
            text.push_str(&more);
        }
        source = s.source();
    }
    text
}

/// A `/path` segment is written every this many samples (and at the first and last).
pub const SCENE_EVERY: usize = 10;

/// The `/butterfly` scene (constant in the body frames it is locked to, about 25 kB of
/// JSON) is re-sent every this many samples (and at the first and last): once a wingbeat
/// at the default output rate, so that a seek lands near one.
pub const BUTTERFLY_EVERY: usize = 100;

/// Messages of a topic written every `every` samples and at the last of `n`.
fn every_and_last(n: usize, every: usize) -> usize {
    if n == 0 {
        0
    } else {
        (n - 1) / every + 1 + usize::from(!(n - 1).is_multiple_of(every))
    }
}

/// The topics written, in order of creation.
pub const TOPICS: &[&str] = &["/tf", "/butterfly", "/path", "/thorax", "/wings", "/loads"];

/// Message counts per topic for a trajectory of `n` samples (for tests and the summary).
pub fn expected_counts(n: usize) -> BTreeMap<&'static str, usize> {
    BTreeMap::from([
        ("/tf", 5 * n),
        ("/butterfly", every_and_last(n, BUTTERFLY_EVERY)),
        ("/path", every_and_last(n, SCENE_EVERY)),
        ("/thorax", n),
        ("/wings", n),
        ("/loads", n),
    ])
}

/// The fixed geometry of the butterfly scene, built once per file.
struct Geometry {
    thorax: Cylinder,
    abdomen: Cylinder,
    /// Triangle list and outline of the right (`[0]`) and left (`[1]`) wing planforms.
    wings: [(Vec<V3>, Vec<V3>); 2],
}

/// The wing planform as a triangle list and a closed outline in the wing frame, `sign`
/// `+1` (right, `y` toward the tip) or `-1` (left).
fn wing_geometry(insect: &Insect, sign: f64) -> (Vec<V3>, Vec<V3>) {
    let w = insect.wing();
    let n = 24;
    let ys: Vec<f64> = (0..=n).map(|k| w.span() * k as f64 / n as f64).collect();
    let le: Vec<V3> = ys
        .iter()
        .map(|&y| V3::from(&Vec3::new(w.leading_edge(y), sign * y, 0.0)))
        .collect();
    let te: Vec<V3> = ys
        .iter()
        .map(|&y| V3::from(&Vec3::new(w.trailing_edge(y), sign * y, 0.0)))
        .collect();
    let mut tris = Vec::with_capacity(6 * n);
    for k in 0..n {
        tris.extend([le[k], te[k], le[k + 1], te[k], te[k + 1], le[k + 1]]);
    }
    let outline = le.iter().chain(te.iter().rev()).copied().collect();
    (tris, outline)
}

impl Geometry {
    fn new(insect: &Insect) -> Self {
        let y90 = danaus_lie::so3::exp_axis(danaus_lie::Axis::Y, std::f64::consts::FRAC_PI_2);
        let cyl = |len: f64, dia: f64, centre: Vec3, color: Color| Cylinder {
            pose: Pose::new(&centre, &y90),
            size: V3 {
                x: dia,
                y: dia,
                z: len,
            },
            bottom_scale: 1.0,
            top_scale: 1.0,
            color,
        };
        let brown = |r, g, b| Color { r, g, b, a: 1.0 };
        Self {
            thorax: cyl(
                insect.thorax_length(),
                insect.thorax_width(),
                Vec3::zeros(),
                brown(0.15, 0.1, 0.05),
            ),
            abdomen: cyl(
                insect.abdomen_length(),
                insect.abdomen_width(),
                Vec3::new(-insect.abdomen_length() / 2.0, 0.0, 0.0),
                brown(0.2, 0.12, 0.05),
            ),
            wings: [wing_geometry(insect, 1.0), wing_geometry(insect, -1.0)],
        }
    }
}

/// The channel ids.
struct Channels {
    tf: u16,
    butterfly: u16,
    path: u16,
    thorax: u16,
    wings: u16,
    loads: u16,
}

/// Streams a trajectory into an MCAP file, one [`Sample`] at a time; see the
/// [module documentation](self) for the topics.
///
/// ```
/// # use danaus::{Duration, Scenario, simulate};
/// use danaus::output::mcap::McapStream;
/// let mut scenario = Scenario::monarch_default();
/// scenario.duration = Duration::Wingbeats(0.2);
/// let trajectory = simulate(&scenario)?;
/// let insect = scenario.resolve()?.insect;
/// let out = std::io::Cursor::new(Vec::new());
/// let mut mcap = McapStream::new(out, &insect, "run.mcap".as_ref())?;
/// for s in &trajectory.samples {
///     mcap.push(s)?;
/// }
/// let bytes = mcap.finish()?.into_inner();
/// assert!(bytes.starts_with(b"\x89MCAP0\r\n"));
/// # Ok::<(), danaus::Error>(())
/// ```
pub struct McapStream<W: Write + Seek> {
    writer: mcap::Writer<W>,
    path: PathBuf,
    channels: Channels,
    geometry: Geometry,
    joints: [Vec3; 3],
    buf: Vec<u8>,
    sequence: u32,
    /// Samples pushed so far.
    count: usize,
    t_origin: f64,
    last_t_ns: u64,
    /// The path since the last scene sample (at most `SCENE_EVERY + 1` points).
    segment: Vec<V3>,
    id: String,
}

impl<W: Write + Seek> std::fmt::Debug for McapStream<W> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("McapStream")
            .field("path", &self.path)
            .field("count", &self.count)
            .finish_non_exhaustive()
    }
}

/// The world frame (z up) from NED: half a turn about north.
fn ned_in_world() -> Mat3 {
    Mat3::from_diagonal(&Vec3::new(1.0, -1.0, -1.0))
}

impl<W: Write + Seek> McapStream<W> {
    /// Starts an MCAP file on `out` for `insect` (its geometry and joint positions);
    /// `path` names the file in errors.
    ///
    /// # Errors
    /// [`Error::Mcap`] naming `path` when the header, schemas or channels cannot be
    /// written.
    pub fn new(out: W, insect: &Insect, path: &Path) -> Result<Self> {
        let err = |e: mcap::McapError| Error::Mcap {
            path: path.to_path_buf(),
            message: with_causes(&e),
        };
        // LZ4 chunks: a quarter of zstd's time per byte here for 1.3x the size, and no
        // compression threads on a shared machine (docs/outputs.md has the measurements).
        let mut writer = mcap::WriteOptions::new()
            .profile("")
            .library(concat!("danaus ", env!("CARGO_PKG_VERSION")))
            .compression(Some(mcap::Compression::Lz4))
            .compression_threads(0)
            .create(out)
            .map_err(err)?;
        let no_meta = BTreeMap::new();
        let mut add = |schema: &serde_json::Value, topic: &str| -> Result<u16> {
            let name = schema["title"].as_str().unwrap_or_default().to_string();
            let bytes = serde_json::to_vec(schema).map_err(|e| Error::Mcap {
                path: path.to_path_buf(),
                message: e.to_string(),
            })?;
            let sid = writer
                .add_schema(&name, "jsonschema", &bytes)
                .map_err(err)?;
            writer
                .add_channel(sid, topic, "json", &no_meta)
                .map_err(err)
        };
        let scene_schema = scene_update_schema();
        let channels = Channels {
            tf: add(&frame_transform_schema(), "/tf")?,
            butterfly: add(&scene_schema, "/butterfly")?,
            path: add(&scene_schema, "/path")?,
            thorax: add(&schemas::thorax_schema(), "/thorax")?,
            wings: add(&schemas::wings_schema(), "/wings")?,
            loads: add(&schemas::loads_schema(), "/loads")?,
        };
        let mass = insect.mass_model();
        Ok(Self {
            writer,
            path: path.to_path_buf(),
            channels,
            geometry: Geometry::new(insect),
            joints: [
                mass.right_wing.joint,
                mass.left_wing.joint,
                mass.abdomen.joint,
            ],
            buf: Vec::with_capacity(1 << 14),
            sequence: 0,
            count: 0,
            t_origin: 0.0,
            last_t_ns: 0,
            segment: Vec::with_capacity(SCENE_EVERY + 1),
            id: String::with_capacity(32),
        })
    }

    fn mcap_err(&self, e: impl std::fmt::Display) -> Error {
        Error::Mcap {
            path: self.path.clone(),
            message: e.to_string(),
        }
    }

    /// Serialises `message` into the reused buffer and writes it on `channel`.
    fn write<M: Serialize>(&mut self, channel: u16, t_ns: u64, message: &M) -> Result<()> {
        self.buf.clear();
        serde_json::to_writer(&mut self.buf, message).map_err(|e| self.mcap_err(e))?;
        self.sequence = self.sequence.wrapping_add(1);
        let header = mcap::records::MessageHeader {
            channel_id: channel,
            sequence: self.sequence,
            log_time: t_ns,
            publish_time: t_ns,
        };
        self.writer
            .write_to_known_channel(&header, &self.buf)
            .map_err(|e| Error::Mcap {
                path: self.path.clone(),
                message: with_causes(&e),
            })
    }

    /// The butterfly scene at `t_ns`.
    fn write_butterfly(&mut self, t_ns: u64) -> Result<()> {
        let stamp = Time::from_ns(t_ns);
        let g = &self.geometry;
        let outline = |i: usize| Line {
            kind: 1,
            pose: Pose::identity(),
            thickness: 1.5,
            scale_invariant: true,
            points: &g.wings[i].1,
            color: Color {
                r: 0.05,
                g: 0.05,
                b: 0.05,
                a: 1.0,
            },
            colors: [],
            indices: [],
        };
        let mesh = |i: usize| Triangles {
            pose: Pose::identity(),
            points: &g.wings[i].0,
            color: Color {
                r: 0.95,
                g: 0.5,
                b: 0.05,
                a: 0.85,
            },
            colors: [],
            indices: [],
        };
        let (lines, meshes) = ([outline(0), outline(1)], [mesh(0), mesh(1)]);
        let entities = [
            SceneEntity {
                cylinders: std::slice::from_ref(&g.thorax),
                ..SceneEntity::empty(stamp, "thorax", "thorax", true)
            },
            SceneEntity {
                cylinders: std::slice::from_ref(&g.abdomen),
                ..SceneEntity::empty(stamp, "abdomen", "abdomen", true)
            },
            SceneEntity {
                lines: &lines[..1],
                triangles: &meshes[..1],
                ..SceneEntity::empty(stamp, "right_wing", "right_wing", true)
            },
            SceneEntity {
                lines: &lines[1..],
                triangles: &meshes[1..],
                ..SceneEntity::empty(stamp, "left_wing", "left_wing", true)
            },
        ];
        let scene = SceneUpdate {
            deletions: [],
            entities: &entities,
        };
        self.buf.clear();
        serde_json::to_writer(&mut self.buf, &scene).map_err(|e| self.mcap_err(e))?;
        let scene_bytes = std::mem::take(&mut self.buf);
        let r = self.write_raw(self.channels.butterfly, t_ns, &scene_bytes);
        self.buf = scene_bytes;
        r
    }

    /// The path segment at `t_ns` (sample `k`); the segment restarts at its last point.
    fn write_path(&mut self, t_ns: u64, k: usize) -> Result<()> {
        let stamp = Time::from_ns(t_ns);
        self.id.clear();
        {
            use std::fmt::Write as _;
            let _ = write!(self.id, "path/{k}");
        }
        let segment = std::mem::take(&mut self.segment);
        let id = std::mem::take(&mut self.id);
        let line = [Line {
            kind: 0,
            pose: Pose::identity(),
            thickness: 2.0,
            scale_invariant: true,
            points: &segment,
            color: Color {
                r: 0.1,
                g: 0.3,
                b: 0.9,
                a: 1.0,
            },
            colors: [],
            indices: [],
        }];
        let entity = [SceneEntity {
            lines: &line,
            ..SceneEntity::empty(stamp, "ned", &id, false)
        }];
        let r = self.write(
            self.channels.path,
            t_ns,
            &SceneUpdate {
                deletions: [],
                entities: &entity,
            },
        );
        let last = segment.last().copied();
        self.segment = segment;
        self.id = id;
        self.segment.clear();
        self.segment.extend(last);
        r
    }

    fn write_raw(&mut self, channel: u16, t_ns: u64, data: &[u8]) -> Result<()> {
        self.sequence = self.sequence.wrapping_add(1);
        let header = mcap::records::MessageHeader {
            channel_id: channel,
            sequence: self.sequence,
            log_time: t_ns,
            publish_time: t_ns,
        };
        self.writer
            .write_to_known_channel(&header, data)
            .map_err(|e| self.mcap_err(with_causes(&e)))
    }

    /// Writes the messages of the next sample. Samples must come in time order.
    ///
    /// # Errors
    /// [`Error::Mcap`] naming the file when `s.t` is not finite or goes back in time, or
    /// when writing fails.
    pub fn push(&mut self, s: &Sample) -> Result<()> {
        if self.count == 0 {
            self.t_origin = s.t.min(0.0);
        }
        let t_ns = ((s.t - self.t_origin) * 1e9).round();
        if !t_ns.is_finite() || (self.count > 0 && (t_ns as u64) < self.last_t_ns) {
            return Err(self.mcap_err(format!(
                "sample {} at t = {} s is not after the previous one",
                self.count, s.t
            )));
        }
        let t_ns = t_ns.max(0.0) as u64;
        let stamp = Time::from_ns(t_ns);
        let ned = ned_in_world();
        let tf = |parent, child, translation: &Vec3, r: &Mat3| FrameTransform {
            timestamp: stamp,
            parent_frame_id: parent,
            child_frame_id: child,
            translation: translation.into(),
            rotation: r.into(),
        };
        let [jr, jl, ja] = self.joints;
        for m in [
            tf("world", "ned", &Vec3::zeros(), &ned),
            tf("ned", "thorax", &s.position, &s.attitude),
            tf("thorax", "right_wing", &jr, &s.right_wing_attitude),
            tf("thorax", "left_wing", &jl, &s.left_wing_attitude),
            tf("thorax", "abdomen", &ja, &s.abdomen_attitude),
        ] {
            self.write(self.channels.tf, t_ns, &m)?;
        }
        self.segment.push((&s.position).into());
        if self.count.is_multiple_of(BUTTERFLY_EVERY) {
            self.write_butterfly(t_ns)?;
        }
        if self.count.is_multiple_of(SCENE_EVERY) {
            self.write_path(t_ns, self.count)?;
        }
        let [roll, pitch, yaw] = s.euler_angles();
        let thorax = Thorax {
            timestamp: stamp,
            t: s.t,
            position: (&s.position).into(),
            velocity: (&s.velocity).into(),
            acceleration: (&s.acceleration).into(),
            roll_deg: roll.to_degrees(),
            pitch_deg: pitch.to_degrees(),
            yaw_deg: yaw.to_degrees(),
            angular_velocity: (&s.angular_velocity).into(),
        };
        self.write(self.channels.thorax, t_ns, &thorax)?;
        let wings = Wings {
            timestamp: stamp,
            t: s.t,
            right: AnglesDeg::from(&s.right_wing),
            left: AnglesDeg::from(&s.left_wing),
            abdomen_pitch_deg: s.abdomen_pitch.to_degrees(),
            downstroke: s.is_downstroke(),
        };
        self.write(self.channels.wings, t_ns, &wings)?;
        let loads = Loads {
            timestamp: stamp,
            t: s.t,
            aero_force: (&s.aero_force).into(),
            coupling_force: (&s.coupling_force).into(),
            right_force: (&s.right_load.force).into(),
            left_force: (&s.left_load.force).into(),
            right_moment: (&s.right_load.moment).into(),
            left_moment: (&s.left_load.moment).into(),
            power_right: s.right_aero_power,
            power_left: s.left_aero_power,
            joint_torque_right: (&s.joint_torques[0]).into(),
            joint_torque_left: (&s.joint_torques[1]).into(),
            joint_torque_abdomen: (&s.joint_torques[2]).into(),
            joint_power: s.joint_power,
        };
        self.write(self.channels.loads, t_ns, &loads)?;
        self.last_t_ns = t_ns;
        self.count += 1;
        Ok(())
    }

    /// Samples pushed so far.
    pub fn len(&self) -> usize {
        self.count
    }

    /// Whether no sample was pushed yet.
    pub fn is_empty(&self) -> bool {
        self.count == 0
    }

    /// Writes the last scene (if the last sample was not a scene sample), the summary and
    /// the footer, and returns the output.
    ///
    /// # Errors
    /// [`Error::Mcap`] naming the file when writing fails.
    pub fn finish(mut self) -> Result<W> {
        if self.count > 0 && !(self.count - 1).is_multiple_of(BUTTERFLY_EVERY) {
            self.write_butterfly(self.last_t_ns)?;
        }
        if self.count > 0 && !(self.count - 1).is_multiple_of(SCENE_EVERY) {
            self.write_path(self.last_t_ns, self.count - 1)?;
        }
        self.writer
            .finish()
            .map_err(|e| self.mcap_err(with_causes(&e)))?;
        Ok(self.writer.into_inner())
    }
}

/// Encodes `trajectory` of `insect` as MCAP bytes in memory (`path` names it in errors).
///
/// # Errors
/// As [`McapStream::push`].
pub fn encode(trajectory: &Trajectory, insect: &Insect, path: &Path) -> Result<Vec<u8>> {
    let mut stream = McapStream::new(Cursor::new(Vec::new()), insect, path)?;
    for s in &trajectory.samples {
        stream.push(s)?;
    }
    Ok(stream.finish()?.into_inner())
}

/// Writes `trajectory.mcap` atomically (streamed into a temporary file beside `path`).
///
/// # Errors
/// As [`McapStream::push`], and [`Error::Write`] when the file cannot be written.
pub fn write_mcap(path: &Path, trajectory: &Trajectory, insect: &Insect) -> Result<()> {
    write_atomic(path, |file| {
        let mut stream = McapStream::new(file, insect, path)?;
        for s in &trajectory.samples {
            stream.push(s)?;
        }
        stream.finish().map(|_| ())
    })
}

#[cfg(test)]
mod tests;

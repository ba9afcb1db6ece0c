//! ParaView output: one VTK PolyData file (.vtp) per frame with grains as points (radius,
//! velocity, spin, force, id) and contacts as lines (normal and tangential force, bonded), broken
//! bonds as points of their own file; the pore-fluid network as its own frames (pore centres as
//! points with pressure and volume, throats as lines); a .pvd collection that indexes the
//! frames of a series.

use crate::atomic_write::write_atomically;
use crate::{Assembly, Error, PoreFluid, ThroatEnd};
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// Writes frames of an assembly into a directory and keeps the .pvd index current.
#[derive(Debug, Clone)]
pub struct VtkSeries {
    directory: PathBuf,
    stem: String,
    frames: Vec<(f64, String)>,
}

fn data_array(out: &mut String, name: &str, components: usize, values: impl Iterator<Item = f64>) {
    let _ = write!(
        out,
        "<DataArray type=\"Float64\" Name=\"{name}\" NumberOfComponents=\"{components}\" format=\"ascii\">"
    );
    for v in values {
        let _ = write!(out, "{v:e} ");
    }
    out.push_str("</DataArray>\n");
}

impl VtkSeries {
    /// A series writing `<stem>_<frame>.vtp` and `<stem>.pvd` into `directory` (created).
    pub fn new(directory: &Path, stem: &str) -> Result<Self, Error> {
        std::fs::create_dir_all(directory).map_err(|e| Error::Io {
            path: directory.display().to_string(),
            reason: e.to_string(),
        })?;
        Ok(VtkSeries { directory: directory.to_path_buf(), stem: stem.into(), frames: vec![] })
    }

    /// Writes the current state as the next frame and rewrites the .pvd; returns the frame path.
    pub fn write_frame(&mut self, a: &Assembly) -> Result<PathBuf, Error> {
        self.push_frame(a.time(), &frame_xml(a))
    }

    /// Writes the fluid network as the next frame (see [`fluid_frame_xml`]) and rewrites the
    /// .pvd; returns the frame path. Keep grains and fluid in separate series.
    pub fn write_fluid_frame(&mut self, fluid: &PoreFluid) -> Result<PathBuf, Error> {
        self.push_frame(fluid.time(), &fluid_frame_xml(fluid))
    }

    fn push_frame(&mut self, time: f64, xml: &str) -> Result<PathBuf, Error> {
        let name = format!("{}_{:05}.vtp", self.stem, self.frames.len());
        let path = self.directory.join(&name);
        write_atomically(&path, xml.as_bytes())?;
        self.frames.push((time, name));
        let mut pvd = String::from(
            "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n",
        );
        for (t, f) in &self.frames {
            let _ = writeln!(pvd, "<DataSet timestep=\"{t:e}\" part=\"0\" file=\"{f}\"/>");
        }
        pvd.push_str("</Collection>\n</VTKFile>\n");
        write_atomically(&self.directory.join(format!("{}.pvd", self.stem)), pvd.as_bytes())?;
        Ok(path)
    }
}

fn int_array(s: &mut String, name: &str, values: &mut dyn Iterator<Item = usize>) {
    let _ = write!(s, "<DataArray type=\"Int64\" Name=\"{name}\" format=\"ascii\">");
    for v in values {
        let _ = write!(s, "{v} ");
    }
    s.push_str("</DataArray>\n");
}

/// The VTK PolyData XML of the fluid network: pore centres as vertices (pressure, pore volume,
/// held by a drained side), throats between domains as lines (transmissibility C/L, gap).
pub fn fluid_frame_xml(fluid: &PoreFluid) -> String {
    let network = fluid.network();
    let domains = network.domains();
    let n = domains.len();
    let links: Vec<_> = network
        .throats()
        .iter()
        .filter_map(|t| match t.other {
            ThroatEnd::Domain(j) => Some((t.domain, j, t)),
            ThroatEnd::Boundary(_) => None,
        })
        .collect();
    let mut s = String::with_capacity(120 * n);
    s.push_str("<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n<PolyData>\n");
    let _ = writeln!(
        s,
        "<Piece NumberOfPoints=\"{n}\" NumberOfVerts=\"{n}\" NumberOfLines=\"{}\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">",
        links.len()
    );
    s.push_str("<Points>\n");
    data_array(&mut s, "Points", 3, domains.iter().flat_map(|d| [d.centre[0], d.centre[1], 0.0]));
    s.push_str("</Points>\n<PointData Scalars=\"pressure\">\n");
    data_array(&mut s, "pressure", 1, fluid.pressures().iter().copied());
    data_array(&mut s, "pore_volume", 1, domains.iter().map(|d| d.volume));
    data_array(
        &mut s,
        "held",
        1,
        (0..n).map(|k| if fluid.held_by(k).is_some() { 1.0 } else { 0.0 }),
    );
    s.push_str("</PointData>\n<CellData>\n");
    let vert_values = (0..n).map(|_| 0.0);
    data_array(
        &mut s,
        "transmissibility",
        1,
        vert_values.chain(links.iter().map(|l| l.2.transmissibility())),
    );
    let vert_values = (0..n).map(|_| 0.0);
    data_array(&mut s, "gap", 1, vert_values.chain(links.iter().map(|l| l.2.gap)));
    s.push_str("</CellData>\n<Verts>\n");
    int_array(&mut s, "connectivity", &mut (0..n));
    int_array(&mut s, "offsets", &mut (1..=n));
    s.push_str("</Verts>\n<Lines>\n");
    int_array(&mut s, "connectivity", &mut links.iter().flat_map(|l| [l.0, l.1]));
    int_array(&mut s, "offsets", &mut (1..=links.len()).map(|k| 2 * k));
    s.push_str("</Lines>\n</Piece>\n</PolyData>\n</VTKFile>\n");
    s
}

/// The VTK PolyData XML of one frame: grains as vertices, contacts as lines.
pub fn frame_xml(a: &Assembly) -> String {
    let g = a.grains();
    let n = g.len();
    let contacts = a.contacts();
    let broken = a.broken_bonds();
    let points = n + broken.len();
    let mut s = String::with_capacity(200 * n);
    s.push_str("<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n<PolyData>\n");
    let _ = writeln!(
        s,
        "<Piece NumberOfPoints=\"{points}\" NumberOfVerts=\"{points}\" NumberOfLines=\"{}\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">",
        contacts.len()
    );
    s.push_str("<Points>\n");
    let broken_at = |k: usize| broken[k - n].position;
    data_array(
        &mut s,
        "Points",
        3,
        (0..points).flat_map(|k| {
            let p = if k < n { g.position(k) } else { broken_at(k) };
            [p[0], p[1], 0.0]
        }),
    );
    s.push_str("</Points>\n<PointData Scalars=\"radius\">\n");
    data_array(&mut s, "radius", 1, (0..points).map(|k| if k < n { g.radius(k) } else { 0.0 }));
    data_array(
        &mut s,
        "velocity",
        3,
        (0..points).flat_map(|k| {
            let v = if k < n { g.velocity(k) } else { [0.0; 2] };
            [v[0], v[1], 0.0]
        }),
    );
    data_array(&mut s, "spin", 1, (0..points).map(|k| if k < n { g.spin(k) } else { 0.0 }));
    data_array(
        &mut s,
        "force",
        3,
        (0..points).flat_map(|k| {
            let f = if k < n { g.force(k) } else { [0.0; 3] };
            [f[0], f[1], 0.0]
        }),
    );
    data_array(&mut s, "id", 1, (0..points).map(|k| if k < n { g.id(k) as f64 } else { -1.0 }));
    data_array(&mut s, "broken_bond", 1, (0..points).map(|k| if k < n { 0.0 } else { 1.0 }));
    s.push_str("</PointData>\n<CellData>\n");
    let vert_values = (0..points).map(|_| 0.0);
    data_array(
        &mut s,
        "normal_force",
        1,
        vert_values.chain(contacts.iter().map(|c| c.normal_force)),
    );
    let vert_values = (0..points).map(|_| 0.0);
    data_array(
        &mut s,
        "tangential_force",
        1,
        vert_values.chain(contacts.iter().map(|c| c.tangential_force)),
    );
    let vert_values = (0..points).map(|_| 0.0);
    data_array(
        &mut s,
        "bonded",
        1,
        vert_values.chain(contacts.iter().map(|c| if c.bonded { 1.0 } else { 0.0 })),
    );
    s.push_str("</CellData>\n<Verts>\n");
    int_array(&mut s, "connectivity", &mut (0..points));
    int_array(&mut s, "offsets", &mut (1..=points));
    s.push_str("</Verts>\n<Lines>\n");
    int_array(&mut s, "connectivity", &mut contacts.iter().flat_map(|c| c.grains));
    int_array(&mut s, "offsets", &mut (1..=contacts.len()).map(|k| 2 * k));
    s.push_str("</Lines>\n</Piece>\n</PolyData>\n</VTKFile>\n");
    s
}

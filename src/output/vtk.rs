//! Particle frames for ParaView: VTK XML PolyData (.vtp, raw appended little-endian data) with
//! one vertex per particle, and a .pvd collection that carries the simulated times.

use super::write_atomic;
use crate::error::OutputError;
use crate::sim::FrameData;
use std::path::Path;

/// The boundary particles of a run, written once beside the frames (where they start).
pub const BOUNDARY_FILE: &str = "boundary.vtp";
/// With a moving boundary body: the collection of the boundary's frames (boundary_NNNNN.vtp).
pub const BOUNDARY_COLLECTION: &str = "boundary.pvd";
/// With conducting walls: the collection of the walls' thermal frames (walls_NNNNN.vtp).
pub const WALLS_COLLECTION: &str = "walls.pvd";
/// The collection of the fluid's frames (frame_NNNNN.vtp), the time series ParaView opens.
pub const FRAMES_COLLECTION: &str = "frames.pvd";
/// An unstable run's last good state, the start of the failed step.
pub const LAST_GOOD_FILE: &str = "last_good.vtp";

/// The walls' thermal frame written beside fluid frame `frame` (frame_NNNNN.vtp -> walls_NNNNN.vtp).
pub fn walls_name(frame: &str) -> String {
    frame.replace("frame_", "walls_")
}

/// The boundary's frame written beside fluid frame `frame` where a boundary body moves
/// (frame_NNNNN.vtp -> boundary_NNNNN.vtp).
pub fn boundary_name(frame: &str) -> String {
    frame.replace("frame_", "boundary_")
}

/// Writes one frame: the point field `id`, then every column of the frame (the scene's views:
/// velocity in m/s, density in kg/m^3, pressure in Pa, and those of its stages).
pub fn write_frame(path: &Path, frame: &FrameData) -> Result<(), OutputError> {
    let mut fields: Vec<PointArray> = vec![("id", "UInt32", 1, bytemuck::cast_slice(&frame.ids))];
    for c in &frame.columns {
        fields.push((
            &c.name,
            "Float32",
            c.components,
            bytemuck::cast_slice(&c.data),
        ));
    }
    write_points(path, &frame.pos, &fields)
}

/// A point field: name, VTK type, components, little-endian data.
pub type PointArray<'a> = (&'a str, &'a str, usize, &'a [u8]);

/// Writes points (m) with their point fields, one vertex per point.
pub fn write_points(
    path: &Path,
    points: &[[f32; 3]],
    fields: &[PointArray],
) -> Result<(), OutputError> {
    let n = points.len();
    let mut appended: Vec<u8> = Vec::new();
    let mut arrays = Vec::new();
    let mut push = |name: &str, ty: &str, comps: usize, data: &[u8], point: bool| {
        let offset = appended.len();
        appended.extend_from_slice(&(data.len() as u32).to_le_bytes());
        appended.extend_from_slice(data);
        arrays.push((name.to_string(), ty.to_string(), comps, offset, point));
    };
    push("points", "Float32", 3, bytemuck::cast_slice(points), false);
    let conn: Vec<i32> = (0..n as i32).collect();
    let offs: Vec<i32> = (1..=n as i32).collect();
    push(
        "connectivity",
        "Int32",
        1,
        bytemuck::cast_slice(&conn),
        false,
    );
    push("offsets", "Int32", 1, bytemuck::cast_slice(&offs), false);
    for (name, ty, comps, data) in fields {
        push(name, ty, *comps, data, true);
    }
    let array = |a: &(String, String, usize, usize, bool)| {
        format!(
            "        <DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\" format=\"appended\" offset=\"{}\"/>\n",
            a.1, a.0, a.2, a.3
        )
    };
    let mut xml = String::new();
    xml.push_str("<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt32\">\n");
    xml.push_str(&format!("  <PolyData>\n    <Piece NumberOfPoints=\"{n}\" NumberOfVerts=\"{n}\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n"));
    xml.push_str("      <PointData>\n");
    for a in arrays.iter().filter(|a| a.4) {
        xml.push_str(&array(a));
    }
    xml.push_str("      </PointData>\n      <Points>\n");
    xml.push_str(&array(&arrays[0]));
    xml.push_str("      </Points>\n      <Verts>\n");
    xml.push_str(&array(&arrays[1]));
    xml.push_str(&array(&arrays[2]));
    xml.push_str(
        "      </Verts>\n    </Piece>\n  </PolyData>\n  <AppendedData encoding=\"raw\">\n_",
    );
    let mut bytes = xml.into_bytes();
    bytes.extend_from_slice(&appended);
    bytes.extend_from_slice(b"\n  </AppendedData>\n</VTKFile>\n");
    write_atomic(path, &bytes)
}

/// The collection file listing every frame with its time (s).
pub fn write_collection(path: &Path, frames: &[(f64, String)]) -> Result<(), OutputError> {
    let mut xml = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n",
    );
    for (t, file) in frames {
        xml.push_str(&format!(
            "    <DataSet timestep=\"{}\" part=\"0\" file=\"{file}\"/>\n",
            super::csv::time(*t)
        ));
    }
    xml.push_str("  </Collection>\n</VTKFile>\n");
    write_atomic(path, xml.as_bytes())
}

/// The frames of a collection written by `write_collection`: (time in s, file name).
pub fn read_collection(path: &Path) -> Result<Vec<(f64, String)>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| e.to_string())?;
    let attr = |line: &str, name: &str| -> Option<String> {
        let tag = format!("{name}=\"");
        let at = line.find(&tag)? + tag.len();
        let end = line[at..].find('"')?;
        Some(line[at..at + end].to_string())
    };
    let mut frames = Vec::new();
    for line in text.lines().filter(|l| l.contains("<DataSet")) {
        let (Some(t), Some(file)) = (attr(line, "timestep"), attr(line, "file")) else {
            return Err(format!(
                "a DataSet without timestep or file: {}",
                line.trim()
            ));
        };
        let t = t
            .parse()
            .map_err(|_| format!("timestep `{t}` is not a number"))?;
        frames.push((t, file));
    }
    Ok(frames)
}

/// A saved frame's positions and the named columns (components from their lengths).
pub fn read_frame_data(path: &Path, names: &[&str]) -> Result<FrameData, String> {
    let mut frame = FrameData::default();
    for name in names {
        let (pos, data) = read_frame(path, name)?;
        let n = pos.len().max(1);
        frame.columns.push(crate::sim::Column {
            name: name.to_string(),
            components: data.len() / n,
            data,
        });
        frame.pos = pos;
    }
    frame.ids = (0..frame.pos.len() as u32).collect();
    Ok(frame)
}

/// Reads back the points and one point field (all its components, flat) of a frame written by
/// `write_frame` (only understands this writer's layout).
pub fn read_frame(path: &Path, field: &str) -> Result<(Vec<[f32; 3]>, Vec<f32>), String> {
    let bytes = std::fs::read(path).map_err(|e| e.to_string())?;
    let start = bytes
        .windows(2)
        .position(|w| w == b"\n_")
        .ok_or("no appended data")?
        + 2;
    let header = String::from_utf8_lossy(&bytes[..start]);
    let offset_of = |name: &str| -> Result<usize, String> {
        let tag = format!("Name=\"{name}\"");
        let at = header.find(&tag).ok_or(format!("no array {name}"))?;
        let rest = &header[at..];
        let o = rest.find("offset=\"").ok_or("no offset")? + 8;
        let end = rest[o..].find('"').ok_or("bad offset")?;
        rest[o..o + end]
            .parse()
            .map_err(|_| "bad offset".to_string())
    };
    let array = |name: &str| -> Result<Vec<f32>, String> {
        let o = start + offset_of(name)?;
        let len = u32::from_le_bytes(bytes[o..o + 4].try_into().unwrap()) as usize;
        Ok(bytemuck::pod_collect_to_vec(&bytes[o + 4..o + 4 + len]))
    };
    let pts = array("points")?;
    let points = pts.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
    Ok((points, array(field)?))
}

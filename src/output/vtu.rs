//! VTK XML output (`.vtu` unstructured grids and `.pvd` collections) for ParaView.
//!
//! # Coordinates
//!
//! The solver works in the axisymmetric meridian plane with points given as `(z, r)` in metres
//! (axial coordinate first, radius second). In the written files every point becomes the VTK
//! point `(x, y, z) = (r, 0, z)`: VTK's **x axis is the radial direction**, VTK's **z axis is the
//! axial direction** and the meridian plane is the VTK plane `y = 0`. Vector cell fields must
//! already be supplied by the caller in that same `(x = r, y = 0, z = axial)` component order;
//! this module does not reorder components.
//!
//! # File format
//!
//! Files are XML `UnstructuredGrid` (`version="1.0"`, `byte_order="LittleEndian"`,
//! `header_type="UInt32"`) with uncompressed, base64-encoded inline binary arrays: `Float64`
//! points and cell data, `Int32` connectivity and offsets, `UInt8` cell types (`VTK_QUAD` = 9
//! for cells, `VTK_LINE` = 3 for boundary faces).
//!
//! Why not vtkio's writer: vtkio 0.6.3 (`Vtk::write_xml`, `export`, `try_into_xml_format`)
//! always emits `connectivity`/`offsets` as `UInt64` (`VertexNumbers::into_xml` returns
//! `Vec<u64>`, even for the `Legacy` form) and hard-codes `header_type="UInt64"`; the fields of
//! its `xml::Cells` are private, so the types cannot be patched after conversion. Some
//! ParaView/VTK readers do not handle 64-bit topology arrays, so the XML is written here with
//! `std::fmt`. The output is read back by vtkio's importer in the tests.
//!
//! Every file is written atomically: the full content goes to a hidden temporary file in the
//! target directory, which is then renamed over the target. All input is checked first; on
//! invalid input (non-finite values, wrong lengths, bad indices) an error is returned and
//! nothing is written.

use super::write_atomic;
use anyhow::{bail, ensure, Context, Result};
use std::collections::HashSet;
use std::fmt::Write as _;
use std::path::Path;

/// One cell-data array: `components` values per cell (1 = scalar, 3 = vector), row-major.
///
/// `values[c * components + k]` is component `k` of cell (or face) `c`.
#[derive(Clone, Copy, Debug)]
pub struct CellField<'a> {
    /// Array name shown in ParaView; must be non-empty and unique within one file.
    pub name: &'a str,
    /// Number of components per cell (>= 1).
    pub components: usize,
    /// `n_cells * components` finite values, cell-major.
    pub values: &'a [f64],
}

/// VTK cell type id of a linear quadrilateral.
const VTK_QUAD: u8 = 9;
/// VTK cell type id of a linear line segment.
const VTK_LINE: u8 = 3;

/// Writes an XML UnstructuredGrid (.vtu) of planar quads: points given as (z, r) in metres are written as
/// VTK (x, y, z) = (r, 0, z), i.e. VTK's z axis is the axial direction and x the radial one; vector fields must
/// already be given in that (x=r, y=0, z=axial) order by the caller. Written atomically (temp file in the same dir, then rename).
///
/// Errors (and writes nothing) if a point is non-finite, a cell references a missing point, or a
/// field has the wrong length, zero components, an empty/duplicate name or a non-finite value.
pub fn write_vtu(
    path: &Path,
    points_zr: &[[f64; 2]],
    cells: &[[usize; 4]],
    cell_fields: &[CellField],
) -> Result<()> {
    check_points(points_zr.iter().enumerate())?;
    for (c, cell) in cells.iter().enumerate() {
        for &p in cell {
            ensure!(
                p < points_zr.len(),
                "cell {c} references point {p}, but there are only {} points",
                points_zr.len()
            );
        }
    }
    check_fields(cell_fields, cells.len(), "cell")?;

    let connectivity: Vec<usize> = cells.iter().flatten().copied().collect();
    let xml = unstructured_grid_xml(points_zr, &connectivity, 4, VTK_QUAD, cell_fields)?;
    write_atomic(path, xml.as_bytes())
}

/// Writes a ParaView collection (.pvd) listing `(timestep_value, relative_file_name)` so ParaView steps through them. Atomic too.
///
/// File names are written verbatim (XML-escaped) and are resolved by ParaView relative to the
/// `.pvd` file's directory. Errors on a non-finite timestep or an empty/control-character name.
pub fn write_pvd(path: &Path, entries: &[(f64, String)]) -> Result<()> {
    let mut xml = String::with_capacity(128 + 80 * entries.len());
    xml.push_str("<?xml version=\"1.0\"?>\n");
    xml.push_str("<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n");
    xml.push_str("  <Collection>\n");
    for (i, (t, file)) in entries.iter().enumerate() {
        ensure!(
            t.is_finite(),
            "pvd entry {i} ({file:?}): timestep {t} is not finite"
        );
        ensure!(!file.is_empty(), "pvd entry {i}: empty file name");
        check_xml_text(file).with_context(|| format!("pvd entry {i}: file name {file:?}"))?;
        // `{:?}` on f64 is the shortest exactly-round-tripping form ("0.0", "1e-7").
        writeln!(
            xml,
            "    <DataSet timestep=\"{t:?}\" group=\"\" part=\"0\" file=\"{}\"/>",
            escape_xml(file)
        )?;
    }
    xml.push_str("  </Collection>\n");
    xml.push_str("</VTKFile>\n");
    write_atomic(path, xml.as_bytes())
}

/// Field data on boundary faces (e.g. y+ on walls): writes the given faces as VTK_LINE cells in a separate .vtu
///
/// Same coordinate mapping, validation and atomic write as [`write_vtu`]; `face_fields` hold one
/// entry (of `components` values) per face. Only the points referenced by `faces` are written,
/// renumbered in order of first use, so the file holds nothing but the boundary.
pub fn write_boundary_vtu(
    path: &Path,
    points_zr: &[[f64; 2]],
    faces: &[[usize; 2]],
    face_fields: &[CellField],
) -> Result<()> {
    let mut local = vec![usize::MAX; points_zr.len()];
    let mut used: Vec<usize> = Vec::new();
    let mut connectivity = Vec::with_capacity(2 * faces.len());
    for (f, face) in faces.iter().enumerate() {
        for &p in face {
            ensure!(
                p < points_zr.len(),
                "face {f} references point {p}, but there are only {} points",
                points_zr.len()
            );
            if local[p] == usize::MAX {
                local[p] = used.len();
                used.push(p);
            }
            connectivity.push(local[p]);
        }
    }
    check_points(used.iter().map(|&p| (p, &points_zr[p])))?;
    check_fields(face_fields, faces.len(), "face")?;

    let points: Vec<[f64; 2]> = used.iter().map(|&p| points_zr[p]).collect();
    let xml = unstructured_grid_xml(&points, &connectivity, 2, VTK_LINE, face_fields)?;
    write_atomic(path, xml.as_bytes())
}

/// Rejects non-finite point coordinates; items are `(original index, (z, r))`.
fn check_points<'a>(points: impl Iterator<Item = (usize, &'a [f64; 2])>) -> Result<()> {
    for (i, &[z, r]) in points {
        ensure!(
            z.is_finite() && r.is_finite(),
            "point {i} has a non-finite coordinate (z, r) = ({z}, {r})"
        );
    }
    Ok(())
}

/// Validates names, component counts, lengths and finiteness of all fields before anything is written.
fn check_fields(fields: &[CellField], n_cells: usize, what: &str) -> Result<()> {
    let mut names = HashSet::new();
    for f in fields {
        ensure!(!f.name.is_empty(), "{what} field with an empty name");
        check_xml_text(f.name).with_context(|| format!("{what} field name {:?}", f.name))?;
        ensure!(
            names.insert(f.name),
            "duplicate {what} field name {:?}",
            f.name
        );
        ensure!(
            f.components >= 1,
            "{what} field {:?}: components must be >= 1",
            f.name
        );
        let expected = n_cells
            .checked_mul(f.components)
            .with_context(|| format!("{what} field {:?}: size overflows", f.name))?;
        ensure!(
            f.values.len() == expected,
            "{what} field {:?}: has {} values, expected {n_cells} {what}s x {} components = {expected}",
            f.name,
            f.values.len(),
            f.components
        );
        if let Some(i) = f.values.iter().position(|v| !v.is_finite()) {
            bail!(
                "{what} field {:?}: non-finite value {} at index {i} ({what} {}, component {})",
                f.name,
                f.values[i],
                i / f.components,
                i % f.components
            );
        }
    }
    Ok(())
}

/// Rejects characters that XML 1.0 cannot represent (control characters other than whitespace)
/// plus tab/newline/CR, which attribute-value normalisation would silently turn into spaces.
fn check_xml_text(s: &str) -> Result<()> {
    if let Some(c) = s.chars().find(|c| c.is_control()) {
        bail!("contains control character {c:?}, not allowed in an XML attribute");
    }
    Ok(())
}

/// Escapes the five XML special characters for use inside a double-quoted attribute.
fn escape_xml(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

/// Builds the complete `.vtu` document for cells of one type with `nv` vertices each.
/// Inputs must already be validated; only the 32-bit range checks happen here.
fn unstructured_grid_xml(
    points_zr: &[[f64; 2]],
    connectivity: &[usize],
    nv: usize,
    cell_type: u8,
    fields: &[CellField],
) -> Result<String> {
    debug_assert_eq!(connectivity.len() % nv, 0);
    let n_cells = connectivity.len() / nv;
    ensure!(
        points_zr.len() <= i32::MAX as usize && connectivity.len() <= i32::MAX as usize,
        "mesh too large for Int32 connectivity/offsets ({} points, {} connectivity entries)",
        points_zr.len(),
        connectivity.len()
    );

    let mut xml = String::new();
    xml.push_str("<?xml version=\"1.0\"?>\n");
    xml.push_str(
        "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" \
         header_type=\"UInt32\">\n",
    );
    xml.push_str("  <UnstructuredGrid>\n");
    writeln!(
        xml,
        "    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{n_cells}\">",
        points_zr.len()
    )?;
    xml.push_str("      <PointData/>\n");
    if fields.is_empty() {
        xml.push_str("      <CellData/>\n");
    } else {
        xml.push_str("      <CellData>\n");
        for f in fields {
            let bytes: Vec<u8> = f.values.iter().flat_map(|v| v.to_le_bytes()).collect();
            push_data_array(&mut xml, "Float64", Some(f.name), f.components, &bytes)?;
        }
        xml.push_str("      </CellData>\n");
    }

    xml.push_str("      <Points>\n");
    let points: Vec<u8> = points_zr
        .iter()
        .flat_map(|&[z, r]| [r, 0.0, z])
        .flat_map(|v| v.to_le_bytes())
        .collect();
    push_data_array(&mut xml, "Float64", None, 3, &points)?;
    xml.push_str("      </Points>\n");

    xml.push_str("      <Cells>\n");
    // Ranges checked above, so these casts are lossless.
    let conn: Vec<u8> = connectivity
        .iter()
        .flat_map(|&p| (p as i32).to_le_bytes())
        .collect();
    push_data_array(&mut xml, "Int32", Some("connectivity"), 1, &conn)?;
    let offsets: Vec<u8> = (1..=n_cells)
        .flat_map(|c| ((c * nv) as i32).to_le_bytes())
        .collect();
    push_data_array(&mut xml, "Int32", Some("offsets"), 1, &offsets)?;
    let types = vec![cell_type; n_cells];
    push_data_array(&mut xml, "UInt8", Some("types"), 1, &types)?;
    xml.push_str("      </Cells>\n");

    xml.push_str("    </Piece>\n");
    xml.push_str("  </UnstructuredGrid>\n");
    xml.push_str("</VTKFile>\n");
    Ok(xml)
}

/// Appends one inline binary `<DataArray>`: base64 of (UInt32 little-endian byte count ++ payload),
/// encoded as a single stream with no interior whitespace (what both VTK and vtkio expect).
fn push_data_array(
    xml: &mut String,
    ty: &str,
    name: Option<&str>,
    components: usize,
    payload: &[u8],
) -> Result<()> {
    let n_bytes = u32::try_from(payload.len())
        .with_context(|| format!("data array {name:?} exceeds 4 GiB (UInt32 header)"))?;
    write!(xml, "        <DataArray type=\"{ty}\"")?;
    if let Some(name) = name {
        write!(xml, " Name=\"{}\"", escape_xml(name))?;
    }
    write!(
        xml,
        " NumberOfComponents=\"{components}\" format=\"binary\">"
    )?;
    let mut raw = Vec::with_capacity(4 + payload.len());
    raw.extend_from_slice(&n_bytes.to_le_bytes());
    raw.extend_from_slice(payload);
    base64::encode_config_buf(&raw, base64::STANDARD, xml);
    xml.push_str("</DataArray>\n");
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;
    use std::sync::atomic::{AtomicU64, Ordering};
    use vtkio::model::{
        Attribute, CellType, DataSet, ElementType, IOBuffer, Piece, UnstructuredGridPiece,
        VertexNumbers, Vtk,
    };

    /// A fresh, unique, empty directory under the system temp dir, removed on drop.
    struct TempDir(PathBuf);

    impl std::ops::Deref for TempDir {
        type Target = Path;
        fn deref(&self) -> &Path {
            &self.0
        }
    }

    impl Drop for TempDir {
        fn drop(&mut self) {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }

    fn temp_dir(tag: &str) -> TempDir {
        static N: AtomicU64 = AtomicU64::new(0);
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map(|d| d.as_nanos())
            .unwrap_or(0);
        let dir = std::env::temp_dir().join(format!(
            "portdamp-vtu-{tag}-{}-{nanos}-{}",
            std::process::id(),
            N.fetch_add(1, Ordering::Relaxed)
        ));
        std::fs::create_dir_all(&dir).unwrap();
        TempDir(dir)
    }

    fn dir_entries(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    /// Two quads side by side along the axis: z in {0, 1, 2} mm, r in {0, 0.5} mm.
    fn mesh() -> (Vec<[f64; 2]>, Vec<[usize; 4]>) {
        let mut pts = Vec::new();
        for &r in &[0.0, 0.5e-3] {
            for &z in &[0.0, 1.0e-3, 2.0e-3] {
                pts.push([z, r]);
            }
        }
        (pts, vec![[0, 1, 4, 3], [1, 2, 5, 4]])
    }

    fn import_piece(path: &Path) -> UnstructuredGridPiece {
        let vtk = Vtk::import(path).expect("vtkio import");
        match vtk.data {
            DataSet::UnstructuredGrid { mut pieces, .. } => {
                assert_eq!(pieces.len(), 1);
                match pieces.remove(0) {
                    Piece::Inline(p) => *p,
                    _ => panic!("expected inline piece"),
                }
            }
            _ => panic!("expected UnstructuredGrid"),
        }
    }

    fn f64s(buf: &IOBuffer) -> Vec<f64> {
        match buf {
            IOBuffer::F64(v) => v.clone(),
            other => panic!("expected F64 buffer, got {other:?}"),
        }
    }

    fn topology(piece: &UnstructuredGridPiece) -> (Vec<u64>, Vec<u64>) {
        match &piece.cells.cell_verts {
            VertexNumbers::XML {
                connectivity,
                offsets,
            } => (connectivity.clone(), offsets.clone()),
            VertexNumbers::Legacy { .. } => panic!("expected XML vertex numbers"),
        }
    }

    /// (name, num_comp, values) of every cell attribute, in file order.
    fn cell_attrs(piece: &UnstructuredGridPiece) -> Vec<(String, usize, Vec<f64>)> {
        piece
            .data
            .cell
            .iter()
            .map(|a| match a {
                Attribute::DataArray(da) => {
                    let nc = match &da.elem {
                        ElementType::Scalars { num_comp, .. } => *num_comp as usize,
                        ElementType::Vectors | ElementType::Normals => 3,
                        ElementType::Generic(n) => *n as usize,
                        other => panic!("unexpected element type {other:?}"),
                    };
                    (da.name.clone(), nc, f64s(&da.data))
                }
                other => panic!("unexpected attribute {other:?}"),
            })
            .collect()
    }

    #[test]
    fn vtu_round_trips_through_vtkio() {
        let dir = temp_dir("roundtrip");
        let path = dir.join("flow_0001.vtu");
        let (pts, cells) = mesh();
        let p = [101325.0, -2.5e-7];
        let u = [0.1, 0.0, 3.0, -0.2, 0.0, 1.0 / 3.0];
        let fields = [
            CellField {
                name: "p",
                components: 1,
                values: &p,
            },
            CellField {
                name: "U",
                components: 3,
                values: &u,
            },
        ];
        write_vtu(&path, &pts, &cells, &fields).unwrap();

        // Raw file: 32-bit topology, no 64-bit arrays at all, no temp file left behind.
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(text.contains("<DataArray type=\"Int32\" Name=\"connectivity\""));
        assert!(text.contains("<DataArray type=\"Int32\" Name=\"offsets\""));
        assert!(text.contains("<DataArray type=\"UInt8\" Name=\"types\""));
        assert!(text.contains("header_type=\"UInt32\""));
        assert!(!text.contains("Int64"), "64-bit array in output:\n{text}");
        assert_eq!(dir_entries(&dir), vec!["flow_0001.vtu".to_string()]);

        let piece = import_piece(&path);
        // (z, r) -> (x, y, z) = (r, 0, z)
        let xyz = f64s(&piece.points);
        assert_eq!(xyz.len(), 3 * pts.len());
        for (i, &[z, r]) in pts.iter().enumerate() {
            assert_eq!(xyz[3 * i..3 * i + 3], [r, 0.0, z], "point {i}");
        }
        assert_eq!(piece.cells.types, vec![CellType::Quad, CellType::Quad]);
        let (conn, offs) = topology(&piece);
        assert_eq!(conn, vec![0, 1, 4, 3, 1, 2, 5, 4]);
        assert_eq!(offs, vec![4, 8]);

        let attrs = cell_attrs(&piece);
        assert_eq!(attrs.len(), 2, "vtkio silently drops unreadable arrays");
        assert_eq!(attrs[0], ("p".to_string(), 1, p.to_vec()));
        assert_eq!(attrs[1], ("U".to_string(), 3, u.to_vec()));
    }

    #[test]
    fn overwrite_replaces_file_and_leaves_no_temp() {
        let dir = temp_dir("overwrite");
        let path = dir.join("a.vtu");
        let (pts, cells) = mesh();
        write_vtu(
            &path,
            &pts,
            &cells,
            &[CellField {
                name: "k",
                components: 1,
                values: &[1.0, 2.0],
            }],
        )
        .unwrap();
        write_vtu(
            &path,
            &pts,
            &cells,
            &[CellField {
                name: "k",
                components: 1,
                values: &[3.0, 4.0],
            }],
        )
        .unwrap();
        assert_eq!(dir_entries(&dir), vec!["a.vtu".to_string()]);
        let attrs = cell_attrs(&import_piece(&path));
        assert_eq!(attrs[0].2, vec![3.0, 4.0]);
    }

    #[test]
    fn no_fields_writes_valid_grid() {
        let dir = temp_dir("nofields");
        let path = dir.join("mesh.vtu");
        let (pts, cells) = mesh();
        write_vtu(&path, &pts, &cells, &[]).unwrap();
        let piece = import_piece(&path);
        assert_eq!(piece.cells.types.len(), 2);
        assert!(piece.data.cell.is_empty());
    }

    #[test]
    fn nan_is_rejected_and_nothing_is_written() {
        let dir = temp_dir("nan");
        let path = dir.join("bad.vtu");
        let (pts, cells) = mesh();
        let u = [0.0, 0.0, 1.0, 0.0, f64::NAN, 1.0];
        let fields = [
            CellField {
                name: "p",
                components: 1,
                values: &[1.0, 2.0],
            },
            CellField {
                name: "U",
                components: 3,
                values: &u,
            },
        ];
        let err = write_vtu(&path, &pts, &cells, &fields)
            .unwrap_err()
            .to_string();
        assert!(err.contains("\"U\"") && err.contains("index 4"), "{err}");
        assert!(!path.exists());
        assert!(
            dir_entries(&dir).is_empty(),
            "left files: {:?}",
            dir_entries(&dir)
        );

        let inf = [1.0, f64::INFINITY];
        let err = write_vtu(
            &path,
            &pts,
            &cells,
            &[CellField {
                name: "T",
                components: 1,
                values: &inf,
            }],
        )
        .unwrap_err()
        .to_string();
        assert!(err.contains("\"T\"") && err.contains("index 1"), "{err}");

        let mut bad_pts = pts.clone();
        bad_pts[3][1] = f64::NAN;
        let err = write_vtu(&path, &bad_pts, &cells, &[])
            .unwrap_err()
            .to_string();
        assert!(err.contains("point 3"), "{err}");
        assert!(dir_entries(&dir).is_empty());
    }

    #[test]
    fn bad_lengths_indices_and_names_are_rejected() {
        let dir = temp_dir("bad");
        let path = dir.join("bad.vtu");
        let (pts, cells) = mesh();
        let short = [1.0, 2.0, 3.0];
        let err = write_vtu(
            &path,
            &pts,
            &cells,
            &[CellField {
                name: "U",
                components: 3,
                values: &short,
            }],
        )
        .unwrap_err()
        .to_string();
        assert!(err.contains("\"U\"") && err.contains("expected"), "{err}");
        assert!(write_vtu(&path, &pts, &[[0, 1, 2, 6]], &[]).is_err());
        let two = [1.0, 2.0];
        let dup = [
            CellField {
                name: "p",
                components: 1,
                values: &two,
            },
            CellField {
                name: "p",
                components: 1,
                values: &two,
            },
        ];
        assert!(write_vtu(&path, &pts, &cells, &dup).is_err());
        assert!(write_vtu(
            &path,
            &pts,
            &cells,
            &[CellField {
                name: "",
                components: 1,
                values: &two
            }]
        )
        .is_err());
        assert!(write_vtu(
            &path,
            &pts,
            &cells,
            &[CellField {
                name: "x",
                components: 0,
                values: &[]
            }]
        )
        .is_err());
        assert!(dir_entries(&dir).is_empty());
    }

    #[test]
    fn field_names_are_xml_escaped() {
        let dir = temp_dir("escape");
        let path = dir.join("e.vtu");
        let (pts, cells) = mesh();
        let name = "a<b & \"c\"";
        write_vtu(
            &path,
            &pts,
            &cells,
            &[CellField {
                name,
                components: 1,
                values: &[1.0, 2.0],
            }],
        )
        .unwrap();
        assert_eq!(cell_attrs(&import_piece(&path))[0].0, name);
    }

    #[test]
    fn boundary_faces_are_lines_on_compacted_points() {
        let dir = temp_dir("boundary");
        let path = dir.join("wall_0001.vtu");
        let (pts, _) = mesh();
        // Outer wall r = 0.5 mm: points 3-4-5 (in reverse to check renumbering).
        let faces = [[5, 4], [4, 3]];
        let yplus = [0.8, 1.2];
        write_boundary_vtu(
            &path,
            &pts,
            &faces,
            &[CellField {
                name: "y+",
                components: 1,
                values: &yplus,
            }],
        )
        .unwrap();
        let piece = import_piece(&path);
        let xyz = f64s(&piece.points);
        assert_eq!(xyz.len(), 9, "only the 3 referenced points are written");
        for (local, &global) in [5usize, 4, 3].iter().enumerate() {
            let [z, r] = pts[global];
            assert_eq!(xyz[3 * local..3 * local + 3], [r, 0.0, z]);
        }
        assert_eq!(piece.cells.types, vec![CellType::Line, CellType::Line]);
        let (conn, offs) = topology(&piece);
        assert_eq!(conn, vec![0, 1, 1, 2]);
        assert_eq!(offs, vec![2, 4]);
        assert_eq!(
            cell_attrs(&piece),
            vec![("y+".to_string(), 1, yplus.to_vec())]
        );

        let bad = [0.8, f64::NAN];
        let path2 = dir.join("wall_0002.vtu");
        let err = write_boundary_vtu(
            &path2,
            &pts,
            &faces,
            &[CellField {
                name: "y+",
                components: 1,
                values: &bad,
            }],
        )
        .unwrap_err()
        .to_string();
        assert!(err.contains("\"y+\"") && err.contains("index 1"), "{err}");
        assert!(!path2.exists());
        assert!(write_boundary_vtu(&path2, &pts, &[[0, 99]], &[]).is_err());
        assert_eq!(dir_entries(&dir), vec!["wall_0001.vtu".to_string()]);
    }

    /// An element of a parsed XML document (element-only: the .pvd holds no text).
    #[derive(Debug)]
    struct Element {
        name: String,
        attrs: Vec<(String, String)>,
        children: Vec<Element>,
    }

    impl Element {
        fn attr(&self, k: &str) -> Option<&str> {
            self.attrs
                .iter()
                .find(|(n, _)| n == k)
                .map(|(_, v)| v.as_str())
        }
    }

    /// Parses a document with quick-xml into its element tree; panics on malformed XML.
    fn parse_xml(doc: &str) -> Element {
        use quick_xml::events::{BytesStart, Event};
        let mut reader = quick_xml::Reader::from_str(doc);
        reader.trim_text(true).check_end_names(true);
        let element = |e: &BytesStart, reader: &quick_xml::Reader<&[u8]>| Element {
            name: String::from_utf8(e.name().to_vec()).unwrap(),
            attrs: e
                .attributes()
                .with_checks(true)
                .map(|a| {
                    let a = a.expect("well-formed attribute");
                    (
                        String::from_utf8(a.key.to_vec()).unwrap(),
                        a.unescape_and_decode_value(reader).expect("valid escapes"),
                    )
                })
                .collect(),
            children: Vec::new(),
        };
        let (mut stack, mut root): (Vec<Element>, Option<Element>) = (Vec::new(), None);
        let mut buf = Vec::new();
        loop {
            let event = reader.read_event(&mut buf).expect("well-formed XML");
            let done = match event {
                Event::Start(e) => {
                    stack.push(element(&e, &reader));
                    None
                }
                Event::Empty(e) => Some(element(&e, &reader)),
                Event::End(_) => Some(stack.pop().expect("balanced tags")),
                Event::Text(t) => {
                    assert!(t.is_empty(), "text content not expected");
                    None
                }
                Event::Eof => break,
                _ => None,
            };
            if let Some(el) = done {
                match stack.last_mut() {
                    Some(parent) => parent.children.push(el),
                    None => root = Some(el),
                }
            }
            buf.clear();
        }
        assert!(stack.is_empty(), "unclosed elements");
        root.expect("no root element")
    }

    #[test]
    fn pvd_is_a_valid_collection() {
        let dir = temp_dir("pvd");
        let path = dir.join("run.pvd");
        let entries = vec![
            (0.0, "flow_0000.vtu".to_string()),
            (1.0e-7, "flow_0001.vtu".to_string()),
            (2.5e-3, "sub dir/flow&co_0002.vtu".to_string()),
        ];
        write_pvd(&path, &entries).unwrap();
        assert_eq!(dir_entries(&dir), vec!["run.pvd".to_string()]);

        let root = parse_xml(&std::fs::read_to_string(&path).unwrap());
        assert_eq!(root.name, "VTKFile");
        assert_eq!(root.attr("type"), Some("Collection"));
        assert_eq!(root.attr("version"), Some("0.1"));
        assert_eq!(root.children.len(), 1);
        let coll = &root.children[0];
        assert_eq!(coll.name, "Collection");
        assert_eq!(coll.children.len(), entries.len());
        for (ds, (t, file)) in coll.children.iter().zip(&entries) {
            assert_eq!(ds.name, "DataSet");
            assert_eq!(ds.attr("timestep").unwrap().parse::<f64>().unwrap(), *t);
            assert_eq!(ds.attr("group"), Some(""));
            assert_eq!(ds.attr("part"), Some("0"));
            assert_eq!(ds.attr("file"), Some(file.as_str()));
        }

        assert!(write_pvd(&dir.join("nan.pvd"), &[(f64::NAN, "a.vtu".into())]).is_err());
        assert!(write_pvd(&dir.join("nl.pvd"), &[(0.0, "a\n.vtu".into())]).is_err());
        assert_eq!(dir_entries(&dir), vec!["run.pvd".to_string()]);
    }
}

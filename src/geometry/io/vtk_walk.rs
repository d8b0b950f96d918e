//! The walk over a VTK XML file's elements that the `.vtp` and `.vtu` readers share: the
//! `<VTKFile>` attributes, the element stack, each `<DataArray>` collected with its text and
//! the element it sits in, and the file type checked at the end. What the arrays mean is the
//! reader's ([`VtkHandler`]).

use quick_xml::events::{BytesStart, Event};

use crate::geometry::io::vtk_xml::{
    Appended, DataArrayTag, FileAttrs, VtkType, decode_data_array, split_appended,
};

/// A complete `<DataArray>`: its attributes, the name of the element it sits in (`Points`,
/// `PointData`, `Polys`, …; empty at the root) and its text (ascii values or base64).
pub(super) struct RawArray {
    /// The tag's attributes.
    pub tag: DataArrayTag,
    /// The enclosing element's name.
    pub parent: Vec<u8>,
    /// The element's text.
    pub text: String,
}

impl RawArray {
    /// The values as f64, read as `ty`. Errors name the array.
    pub fn decode(
        &self,
        ty: VtkType,
        file: &FileAttrs,
        appended: Option<Appended>,
    ) -> Result<Vec<f64>, String> {
        let t = &self.tag;
        decode_data_array(&t.name, &t.format, &self.text, t.offset, ty, file, appended)
    }
}

/// What a reader does with the elements of the file, in file order.
pub(super) trait VtkHandler {
    /// An element other than `<VTKFile>` and `<DataArray>` opens (e.g. `<Piece>`); an empty
    /// one (`<Piece/>`) is not closed.
    fn open(&mut self, e: &BytesStart) -> Result<(), String>;
    /// A `<DataArray>` is complete.
    fn array(
        &mut self,
        arr: RawArray,
        file: &FileAttrs,
        appended: Option<Appended>,
    ) -> Result<(), String>;
    /// An element other than `<DataArray>` closes (its name).
    fn close(&mut self, name: &[u8]) -> Result<(), String>;
}

/// Walks the bytes of a VTK XML file whose `<VTKFile type>` must be `kind`, telling `h` about
/// its elements. The error is the defect (without the file name).
pub(super) fn walk(bytes: &[u8], kind: &str, h: &mut impl VtkHandler) -> Result<(), String> {
    // Raw appended data is arbitrary binary: split it off before the XML parser sees it.
    let (xml, appended) = split_appended(bytes)?;
    let mut reader = quick_xml::Reader::from_reader(xml);
    let mut buf = Vec::new();
    let mut file = FileAttrs::default();
    // Element names from the root down to the current one.
    let mut stack: Vec<Vec<u8>> = Vec::new();
    let mut current: Option<RawArray> = None;
    let mut seen_vtkfile = false;
    loop {
        let ev = reader
            .read_event_into(&mut buf)
            .map_err(|e| format!("malformed XML: {e}"))?;
        match ev {
            Event::Start(ref e) | Event::Empty(ref e) => {
                let empty = matches!(ev, Event::Empty(_));
                let name = e.name().as_ref().to_vec();
                match name.as_slice() {
                    b"VTKFile" => {
                        seen_vtkfile = true;
                        file = FileAttrs::from_tag(e)?;
                    }
                    b"DataArray" => {
                        let arr = RawArray {
                            tag: DataArrayTag::parse(e)?,
                            parent: stack.last().cloned().unwrap_or_default(),
                            text: String::new(),
                        };
                        if empty {
                            h.array(arr, &file, appended)?;
                        } else {
                            current = Some(arr);
                        }
                    }
                    _ => h.open(e)?,
                }
                if !empty {
                    stack.push(name);
                }
            }
            Event::Text(t) => {
                if let Some(arr) = current.as_mut()
                    && stack.last().map(|n| n.as_slice()) == Some(b"DataArray")
                {
                    arr.text
                        .push_str(&t.decode().map_err(|e| format!("text: {e}"))?);
                }
            }
            Event::End(e) => {
                stack.pop();
                match e.name().as_ref() {
                    b"DataArray" => {
                        if let Some(arr) = current.take() {
                            h.array(arr, &file, appended)?;
                        }
                    }
                    name => h.close(name)?,
                }
            }
            Event::Eof => break,
            _ => {}
        }
        buf.clear();
    }
    if !seen_vtkfile {
        return Err("no <VTKFile> element".into());
    }
    if file.kind != kind {
        return Err(format!("VTKFile type is {:?}, not {kind}", file.kind));
    }
    Ok(())
}

//! NPY format 1.0 (numpy.org/neps/nep-0001-npy-format.html), little-endian, C order.

/// Element types written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dtype {
    /// `<f4`.
    F32,
    /// `<f8`.
    F64,
    /// `<i8`.
    I64,
    /// `|b1` (one byte, 0 or 1).
    Bool,
    /// `<U{n}`: fixed-width UTF-32 strings of n code points.
    Unicode(usize),
}

impl Dtype {
    /// The `descr` string of the header.
    pub fn descr(&self) -> String {
        match self {
            Dtype::F32 => "<f4".into(),
            Dtype::F64 => "<f8".into(),
            Dtype::I64 => "<i8".into(),
            Dtype::Bool => "|b1".into(),
            Dtype::Unicode(n) => format!("<U{n}"),
        }
    }
}

/// The header: magic, version 1.0, header length, and the dict padded with spaces and a
/// newline so that the data starts at a multiple of 64 bytes.
pub fn header(dtype: Dtype, shape: &[usize]) -> Vec<u8> {
    let shape_text = match shape {
        [n] => format!("({n},)"),
        dims => format!(
            "({})",
            dims.iter()
                .map(|d| d.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
    };
    let mut dict = format!(
        "{{'descr': '{}', 'fortran_order': False, 'shape': {shape_text}, }}",
        dtype.descr()
    );
    let unpadded = 10 + dict.len() + 1;
    dict.push_str(&" ".repeat((64 - unpadded % 64) % 64));
    dict.push('\n');
    let mut out = Vec::with_capacity(10 + dict.len());
    out.extend_from_slice(b"\x93NUMPY\x01\x00");
    out.extend_from_slice(&(dict.len() as u16).to_le_bytes());
    out.extend_from_slice(dict.as_bytes());
    out
}

/// A float32 array of `shape` (row-major).
pub fn f32_array(shape: &[usize], data: &[f32]) -> Vec<u8> {
    let mut out = header(Dtype::F32, shape);
    out.reserve(data.len() * 4);
    for v in data {
        out.extend_from_slice(&v.to_le_bytes());
    }
    out
}

/// A float64 vector.
pub fn f64_array(data: &[f64]) -> Vec<u8> {
    f64_matrix(&[data.len()], data)
}

/// A float64 array of `shape` (row-major).
pub fn f64_matrix(shape: &[usize], data: &[f64]) -> Vec<u8> {
    let mut out = header(Dtype::F64, shape);
    out.reserve(data.len() * 8);
    for v in data {
        out.extend_from_slice(&v.to_le_bytes());
    }
    out
}

/// An int64 vector.
pub fn i64_array(data: &[i64]) -> Vec<u8> {
    let mut out = header(Dtype::I64, &[data.len()]);
    for v in data {
        out.extend_from_slice(&v.to_le_bytes());
    }
    out
}

/// A bool vector.
pub fn bool_array(data: &[bool]) -> Vec<u8> {
    let mut out = header(Dtype::Bool, &[data.len()]);
    out.extend(data.iter().map(|&b| u8::from(b)));
    out
}

/// A vector of strings (`<U{longest}`).
pub fn str_array(data: &[&str]) -> Vec<u8> {
    let width = data
        .iter()
        .map(|s| s.chars().count())
        .max()
        .unwrap_or(1)
        .max(1);
    let mut out = header(Dtype::Unicode(width), &[data.len()]);
    for s in data {
        let mut n = 0;
        for c in s.chars() {
            out.extend_from_slice(&(c as u32).to_le_bytes());
            n += 1;
        }
        for _ in n..width {
            out.extend_from_slice(&0u32.to_le_bytes());
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_is_aligned_and_well_formed() {
        // NPY 1.0: 6-byte magic, version 1.0, u16 LE length, dict ending in '\n', data at a
        // multiple of 64 (the alignment numpy itself writes).
        for shape in [&[3usize][..], &[1000, 20], &[0]] {
            let h = header(Dtype::F32, shape);
            assert_eq!(&h[..8], b"\x93NUMPY\x01\x00");
            assert_eq!(h.len() % 64, 0, "{shape:?}");
            let len = u16::from_le_bytes([h[8], h[9]]) as usize;
            assert_eq!(10 + len, h.len());
            assert_eq!(*h.last().unwrap(), b'\n');
        }
        let h = String::from_utf8(header(Dtype::F32, &[5])[10..].to_vec()).unwrap();
        assert!(h.starts_with("{'descr': '<f4', 'fortran_order': False, 'shape': (5,), }"));
    }

    #[test]
    fn data_follows_the_header() {
        let a = f32_array(&[2], &[1.0, -2.5]);
        // 1.0 = 0x3f800000 and −2.5 = 0xc0200000 (IEEE 754), little-endian.
        let h = header(Dtype::F32, &[2]).len();
        assert_eq!(&a[h..], &[0, 0, 0x80, 0x3f, 0, 0, 0x20, 0xc0]);
        let s = str_array(&["ab", "c"]);
        // Two strings of width 2, 4 bytes per code point.
        assert_eq!(s.len() - header(Dtype::Unicode(2), &[2]).len(), 16);
    }
}

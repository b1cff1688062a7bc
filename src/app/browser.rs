//! The browser's stand-ins for the file system (wasm32 only): downloads for what the desktop
//! explorer writes (CSV, PNG, TOML), and the browser's file dialog for loading a TOML.

use std::cell::RefCell;
use std::rc::Rc;
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

/// Offers `bytes` as a download named `name` (an object URL clicked through an `<a download>`).
pub fn download(name: &str, mime: &str, bytes: &[u8]) -> Result<(), String> {
    let js = |e: JsValue| format!("the download of {name} failed: {e:?}");
    let parts = js_sys::Array::new();
    parts.push(&js_sys::Uint8Array::from(bytes));
    let options = web_sys::BlobPropertyBag::new();
    options.set_type(mime);
    let blob =
        web_sys::Blob::new_with_u8_array_sequence_and_options(&parts, &options).map_err(js)?;
    let url = web_sys::Url::create_object_url_with_blob(&blob).map_err(js)?;
    let document = web_sys::window()
        .and_then(|w| w.document())
        .ok_or_else(|| format!("the download of {name} failed: no document"))?;
    let a: web_sys::HtmlAnchorElement = document.create_element("a").map_err(js)?.unchecked_into();
    a.set_href(&url);
    a.set_download(name);
    a.click();
    web_sys::Url::revoke_object_url(&url).map_err(js)?;
    Ok(())
}

/// A PNG of an RGBA image (8 bits per channel, rows top to bottom).
pub fn png_bytes(width: u32, height: u32, rgba: &[u8]) -> Result<Vec<u8>, String> {
    let mut out = Vec::new();
    let mut encoder = png::Encoder::new(&mut out, width, height);
    encoder.set_color(png::ColorType::Rgba);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header().map_err(|e| e.to_string())?;
    writer.write_image_data(rgba).map_err(|e| e.to_string())?;
    writer.finish().map_err(|e| e.to_string())?;
    Ok(out)
}

/// A file chosen in the browser's file dialog: its name and text, or why it could not be read.
pub type Picked = Result<(String, String), String>;

/// The browser's file dialog (an `<input type=file>`): [`FilePicker::open`] shows it, and the
/// chosen file's text arrives later, polled with [`FilePicker::take`].
#[derive(Default)]
pub struct FilePicker {
    slot: Rc<RefCell<Option<Picked>>>,
}

impl FilePicker {
    /// Shows the dialog for files ending in `accept` (e.g. ".toml"); `wake` asks for a frame
    /// once the file has been read.
    pub fn open(&self, accept: &str, wake: impl Fn() + 'static) -> Result<(), String> {
        let js = |e: JsValue| format!("the file dialog failed: {e:?}");
        let document = web_sys::window()
            .and_then(|w| w.document())
            .ok_or("the file dialog failed: no document")?;
        let input: web_sys::HtmlInputElement = document
            .create_element("input")
            .map_err(js)?
            .unchecked_into();
        input.set_type("file");
        input.set_accept(accept);
        let slot = Rc::clone(&self.slot);
        let chosen = input.clone();
        let on_change = Closure::once_into_js(move || {
            let Some(file) = chosen.files().and_then(|f| f.get(0)) else {
                return;
            };
            let name = file.name();
            wasm_bindgen_futures::spawn_local(async move {
                let text = wasm_bindgen_futures::JsFuture::from(file.text()).await;
                *slot.borrow_mut() = Some(match text.ok().and_then(|t| t.as_string()) {
                    Some(t) => Ok((name, t)),
                    None => Err(format!("{name} could not be read as text")),
                });
                wake();
            });
        });
        input.set_onchange(Some(on_change.unchecked_ref()));
        input.click();
        Ok(())
    }

    /// The chosen file, once read (then the slot is empty again).
    pub fn take(&self) -> Option<Picked> {
        self.slot.borrow_mut().take()
    }
}

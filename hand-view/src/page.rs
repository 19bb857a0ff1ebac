//! The HTML page: `web/page.html` with the scene JSON, an import map for
//! three.js (CDN addresses with integrity hashes, or the files inlined as
//! `data:` modules) and our own modules of `web/src/` inlined.

use base64::Engine;
use serde_json::{json, Map, Value};

use crate::error::Result;
use crate::scene::Scene;
use crate::three_js::{cdn_url, read_installed, ThreeSource, THREE_FILES};

/// The page template.
const TEMPLATE: &str = include_str!("../web/page.html");
/// The page's entry module.
const VIEWER: &str = include_str!("../web/src/viewer.js");
/// Our modules the entry imports, by specifier (the `imports` of
/// `web/package.json`, so Node resolves them the same way).
const MODULES: [(&str, &str); 3] = [
    ("#kinematics", include_str!("../web/src/kinematics.js")),
    ("#contacts", include_str!("../web/src/contacts.js")),
    ("#plots", include_str!("../web/src/plots.js")),
];

/// A JavaScript module as a `data:` URL.
fn data_url(source: &str) -> String {
    format!(
        "data:text/javascript;base64,{}",
        base64::engine::general_purpose::STANDARD.encode(source)
    )
}

/// The import map: our modules inlined, three.js from `three`.
fn import_map(three: &ThreeSource) -> Result<String> {
    let mut imports = Map::new();
    let mut integrity = Map::new();
    for (specifier, source) in MODULES {
        imports.insert(specifier.into(), Value::String(data_url(source)));
    }
    for file in &THREE_FILES {
        let address = match three {
            ThreeSource::Cdn => {
                let url = cdn_url(file);
                integrity.insert(url.clone(), Value::String(file.integrity.into()));
                url
            }
            ThreeSource::Inline(dir) => data_url(&read_installed(dir, file)?),
        };
        imports.insert(file.specifier.into(), Value::String(address));
    }
    let mut map = json!({ "imports": imports });
    if !integrity.is_empty() {
        map["integrity"] = Value::Object(integrity);
    }
    Ok(map.to_string())
}

/// The whole page of `scene`, three.js from `three`.
pub fn page_html(scene: &Scene, three: &ThreeSource) -> Result<String> {
    Ok(TEMPLATE
        .replace("{{IMPORT_MAP}}", &import_map(three)?)
        .replace("{{TITLE}}", &html_escape(scene.model_name()))
        .replace("{{SCENE}}", &scene.to_embedded_json()?)
        .replace("{{VIEWER}}", VIEWER))
}

/// `text` with `&`, `<`, `>` and `"` escaped for HTML.
fn html_escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

#[cfg(test)]
mod tests {
    use super::*;
    use hand_kinematics::builtin;

    #[test]
    fn the_cdn_page_pins_every_three_file_with_its_hash() {
        let scene = Scene::new(&builtin::seed_finger().unwrap()).unwrap();
        let page = page_html(&scene, &ThreeSource::Cdn).unwrap();
        for file in &THREE_FILES {
            let url = cdn_url(file);
            assert!(url.contains("three@0.170.0/"), "{url}");
            assert!(
                page.contains(&format!("\"{url}\":\"{}\"", file.integrity)),
                "{url}"
            );
        }
        assert!(!page.contains("{{"), "a placeholder is left");
        assert!(page.contains("<title>dexhand view: seed_finger</title>"));
    }

    #[test]
    fn the_scene_cannot_close_its_script_element() {
        let mut model = builtin::seed_finger().unwrap();
        model.name = "a</script><b>".into();
        let page = page_html(&Scene::new(&model).unwrap(), &ThreeSource::Cdn).unwrap();
        assert_eq!(
            page.matches("</script>").count(),
            3,
            "import map, scene, viewer"
        );
        assert!(page.contains("a&lt;/script&gt;&lt;b&gt;"));
    }
}

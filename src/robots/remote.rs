//! Robots by link: a URDF fetched from a URL (`#urdf=URL` in the web app), and the rule that
//! turns each of its mesh references into one URL to fetch. No network code here (the web app
//! fetches); only the rules, so they are the same everywhere and tested natively.
//!
//! A mesh reference becomes a URL as follows (`U` is the URDF's URL, `D` its folder):
//! - `package://NAME/rest`: with an override `packages=NAME=URL`, `URL/rest`; otherwise the
//!   package is the nearest folder of `D` named `NAME` (`…/NAME/rest`); otherwise, when a
//!   folder of `rest` is also a folder of `D`, the two are the same folder (the last such;
//!   `package://example-robot-data/robots/ur_description/meshes/x.dae` for a URDF under
//!   `…/ur_description/urdf/`); otherwise, when `D` is named `urdf` or `robots` (the ROS layouts
//!   `NAME/urdf/x.urdf`, `NAME/robots/x.urdf`), its parent; otherwise `D` itself.
//! - `file:///…/rest` (xacro writes absolute paths): aligned the same way, the last folder of
//!   the path that is also a folder of `D`; without one, the reference is not fetched
//!   (reported as missing).
//! - `http(s)://…`: as it is.
//! - a relative path: against `D`, as a browser resolves links.
//!
//! One URL per reference, and no guessing by trial fetches: a course page that ships
//! `robots/arm_description/{urdf,meshes}/…` next to the app works with any of these layouts.

/// Why a URL robot cannot be set up.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RemoteError {
    /// The URL is not an absolute `http(s)` URL (after resolving against the page).
    #[error("'{url}' is not an http(s) URL")]
    NotHttp {
        /// The URL.
        url: String,
    },
    /// A `packages` entry is not `NAME=URL`.
    #[error("packages: '{entry}' is not NAME=URL")]
    BadPackage {
        /// The entry.
        entry: String,
    },
}

/// A URDF at a URL, with package overrides.
#[derive(Debug, Clone, PartialEq)]
pub struct RemoteUrdf {
    url: String,
    packages: Vec<(String, String)>,
}

/// Whether `url` starts with `http://` or `https://` (any case).
fn is_http(url: &str) -> bool {
    let lower = url.get(..8).unwrap_or(url).to_ascii_lowercase();
    lower.starts_with("http://") || lower.starts_with("https://")
}

/// `scheme://authority` and the path (starting with `/`) of an absolute URL, without query and
/// fragment.
fn split(url: &str) -> Option<(&str, &str)> {
    let url = url.split(['#', '?']).next().unwrap_or(url);
    let after_scheme = url.find("://")? + 3;
    let path_start = url[after_scheme..].find('/').map_or(url.len(), |i| after_scheme + i);
    Some((&url[..path_start], &url[path_start..]))
}

/// Removes `.` and `..` segments of a `/`-rooted path (`..` above the top is dropped).
fn normalize_path(path: &str) -> String {
    let mut parts: Vec<&str> = Vec::new();
    let trailing = path.ends_with('/') && path.len() > 1;
    for part in path.split('/') {
        match part {
            "" | "." => {}
            ".." => {
                parts.pop();
            }
            p => parts.push(p),
        }
    }
    let mut out = format!("/{}", parts.join("/"));
    if trailing && !parts.is_empty() {
        out.push('/');
    }
    out
}

/// `reference` resolved against the absolute URL `base`, as a browser resolves a link.
///
/// ```
/// use jaclab::robots::remote::resolve_url;
/// let page = "http://127.0.0.1:8080/course/index.html#urdf=x";
/// assert_eq!(resolve_url(page, "robots/a.urdf").as_deref(), Some("http://127.0.0.1:8080/course/robots/a.urdf"));
/// assert_eq!(resolve_url(page, "../b.urdf").as_deref(), Some("http://127.0.0.1:8080/b.urdf"));
/// assert_eq!(resolve_url(page, "/c.urdf").as_deref(), Some("http://127.0.0.1:8080/c.urdf"));
/// assert_eq!(resolve_url(page, "https://h/d.urdf").as_deref(), Some("https://h/d.urdf"));
/// ```
pub fn resolve_url(base: &str, reference: &str) -> Option<String> {
    let reference = reference.trim();
    if reference.contains("://") {
        let (origin, path) = split(reference)?;
        return Some(format!("{origin}{}", normalize_path(path)));
    }
    let (origin, base_path) = split(base)?;
    if let Some(rest) = reference.strip_prefix("//") {
        let scheme = &origin[..origin.find("://")?];
        return resolve_url(base, &format!("{scheme}://{rest}"));
    }
    let path = if reference.starts_with('/') {
        reference.to_owned()
    } else {
        let folder = &base_path[..base_path.rfind('/').map_or(0, |i| i + 1)];
        format!("{folder}{reference}")
    };
    let path = path.split(['#', '?']).next().unwrap_or_default();
    Some(format!("{origin}{}", normalize_path(path)))
}

impl RemoteUrdf {
    /// The URDF at the absolute `url`, with `packages` overrides (`NAME` → absolute base URL).
    pub fn new(url: &str, packages: Vec<(String, String)>) -> Result<Self, RemoteError> {
        let has_host =
            |u: &str| split(u).is_some_and(|(origin, _)| origin.len() > origin.find("://").map_or(0, |i| i + 3));
        let http = |u: &str| is_http(u) && has_host(u);
        if !http(url) {
            return Err(RemoteError::NotHttp { url: url.to_owned() });
        }
        for (_, base) in &packages {
            if !http(base) {
                return Err(RemoteError::NotHttp { url: base.clone() });
            }
        }
        let packages = packages.into_iter().map(|(n, b)| (n, b.trim_end_matches('/').to_owned())).collect();
        Ok(Self { url: url.to_owned(), packages })
    }

    /// Parses the fragment's `packages` value, `NAME=URL[,NAME=URL…]` (URLs resolved against
    /// `page`).
    pub fn parse_packages(page: &str, text: &str) -> Result<Vec<(String, String)>, RemoteError> {
        text.split(',')
            .filter(|e| !e.trim().is_empty())
            .map(|entry| {
                let bad = || RemoteError::BadPackage { entry: entry.to_owned() };
                let (name, url) = entry.split_once('=').ok_or_else(bad)?;
                let (name, url) = (name.trim(), url.trim());
                if name.is_empty() || url.is_empty() {
                    return Err(bad());
                }
                Ok((name.to_owned(), resolve_url(page, url).ok_or_else(bad)?))
            })
            .collect()
    }

    /// The URDF's URL.
    pub fn url(&self) -> &str {
        &self.url
    }

    /// The package overrides.
    pub fn packages(&self) -> &[(String, String)] {
        &self.packages
    }

    /// Where a fetched file is kept in the robot's [`crate::robots::files::FileSet`]: its URL
    /// without the scheme (`host:port/path`).
    pub fn file_path(url: &str) -> String {
        let without_scheme = url.split_once("://").map_or(url, |(_, rest)| rest);
        crate::robots::files::normalize(without_scheme.split(['#', '?']).next().unwrap_or_default())
    }

    /// The URL to fetch for a mesh reference of the URDF (module docs), or `None` when no URL
    /// can be derived.
    pub fn mesh_url(&self, uri: &str) -> Option<String> {
        let (origin, urdf_path) = split(&self.url)?;
        let folders: Vec<&str> = urdf_path.split('/').filter(|s| !s.is_empty()).collect();
        let folders = &folders[..folders.len().saturating_sub(1)];
        let prefix =
            |n: usize| format!("{origin}/{}", folders[..n].iter().map(|f| format!("{f}/")).collect::<String>());
        // `path`'s last folder that is also a folder of `D`, joined onto that folder of `D`.
        let aligned = |path: &str| {
            let parts: Vec<&str> = path.split('/').filter(|s| !s.is_empty()).collect();
            let dirs = &parts[..parts.len().saturating_sub(1)];
            let (at, folder) = dirs
                .iter()
                .enumerate()
                .rev()
                .find_map(|(i, d)| folders.iter().rposition(|f| f == d).map(|f| (i, f)))?;
            resolve_url(&prefix(folder + 1), &parts[at + 1..].join("/"))
        };
        if let Some(rest) = uri.strip_prefix("package://") {
            let (package, inner) = rest.split_once('/')?;
            if let Some((_, base)) = self.packages.iter().find(|(n, _)| n == package) {
                return resolve_url(&format!("{base}/"), inner);
            }
            if let Some(i) = folders.iter().rposition(|f| *f == package) {
                return resolve_url(&prefix(i + 1), inner);
            }
            if let Some(url) = aligned(inner) {
                return Some(url);
            }
            let root = if matches!(folders.last(), Some(&"urdf") | Some(&"robots")) {
                prefix(folders.len() - 1)
            } else {
                prefix(folders.len())
            };
            return resolve_url(&root, inner);
        }
        if uri.trim().is_empty() {
            return None;
        }
        if is_http(uri) {
            // Fetched as written, query and all (`…/m.stl?raw=true`).
            return Some(uri.to_owned());
        }
        if let Some(path) = uri.strip_prefix("file://") {
            return aligned(path);
        }
        if uri.contains("://") {
            // Another scheme (`model://`, Gazebo's): no URL for it.
            return None;
        }
        resolve_url(&prefix(folders.len()), uri)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn package_references_follow_the_documented_rule() {
        let ros = RemoteUrdf::new("http://h:8/site/robots/ur_description/urdf/ur5.urdf", vec![]).unwrap();
        let m = |r: &RemoteUrdf, uri: &str| r.mesh_url(uri);
        // The package's folder is in the URL.
        assert_eq!(
            m(&ros, "package://ur_description/meshes/ur5/visual/base.dae").as_deref(),
            Some("http://h:8/site/robots/ur_description/meshes/ur5/visual/base.dae")
        );
        // A package folder that the URL does not have, with a folder the URL has.
        assert_eq!(
            m(&ros, "package://example-robot-data/robots/ur_description/meshes/ur5/visual/base.dae").as_deref(),
            Some("http://h:8/site/robots/ur_description/meshes/ur5/visual/base.dae")
        );
        // Another name: the folder above `urdf/`.
        assert_eq!(
            m(&ros, "package://ur5_description/meshes/a.stl").as_deref(),
            Some("http://h:8/site/robots/ur_description/meshes/a.stl")
        );
        // A flat layout: the URDF's own folder.
        let flat = RemoteUrdf::new("https://h/arm/arm.urdf?v=2", vec![]).unwrap();
        assert_eq!(m(&flat, "package://arm_description/meshes/a.stl").as_deref(), Some("https://h/arm/meshes/a.stl"));
        // Overrides win, relative paths resolve like links, absolute URLs stay.
        let over = RemoteUrdf::new(
            "http://h/x/urdf/r.urdf",
            RemoteUrdf::parse_packages("http://h/course/page.html", "gripper=../shared/gripper_description").unwrap(),
        )
        .unwrap();
        assert_eq!(
            m(&over, "package://gripper/meshes/g.stl").as_deref(),
            Some("http://h/shared/gripper_description/meshes/g.stl")
        );
        assert_eq!(m(&over, "../meshes/../meshes/b.stl").as_deref(), Some("http://h/x/meshes/b.stl"));
        assert_eq!(m(&over, "https://cdn/m.stl?raw=true").as_deref(), Some("https://cdn/m.stl?raw=true"));
        assert_eq!(m(&over, "model://gazebo_model/mesh.dae"), None);
        assert_eq!(m(&over, ""), None);
        // xacro's absolute paths: the last folder that the URL also has.
        assert_eq!(
            m(&ros, "file:///home/me/ws/src/ur_description/meshes/ur5/visual/base.dae").as_deref(),
            Some("http://h:8/site/robots/ur_description/meshes/ur5/visual/base.dae")
        );
        assert_eq!(m(&ros, "file:///opt/elsewhere/m.stl"), None);
        assert_eq!(RemoteUrdf::file_path("http://h:8/a/./b/m.stl?x"), "h:8/a/b/m.stl");
    }

    #[test]
    fn bad_urls_and_packages() {
        assert!(matches!(RemoteUrdf::new("robots/a.urdf", vec![]), Err(RemoteError::NotHttp { .. })));
        assert!(matches!(RemoteUrdf::new("file:///a.urdf", vec![]), Err(RemoteError::NotHttp { .. })));
        assert!(matches!(RemoteUrdf::new("http://", vec![]), Err(RemoteError::NotHttp { .. })));
        assert!(RemoteUrdf::new("HTTPS://Host/a.urdf", vec![]).is_ok());
        assert!(matches!(RemoteUrdf::parse_packages("http://h/", "noequals"), Err(RemoteError::BadPackage { .. })));
        assert!(matches!(RemoteUrdf::parse_packages("http://h/", "=x"), Err(RemoteError::BadPackage { .. })));
        assert_eq!(
            RemoteUrdf::parse_packages("http://h/p/", "a=m, b=/n").unwrap(),
            [("a".to_owned(), "http://h/p/m".to_owned()), ("b".to_owned(), "http://h/n".to_owned())]
        );
    }
}

//! The organizer page in a real browser: Chromium driven over WebDriver
//! (chromedriver), against the service started on a free port with the
//! paper's state8 case. A robot's token sees the Levodopa at Wednesday noon,
//! the hint after a pause, an explanation whose facts carry their source
//! labels, and the next hint after the pill is tapped out; a caregiver's
//! token forgets a preference and it leaves the list and the plan; another
//! person's token gets an access error and no data. The browser's log must
//! hold no error. Screenshots go to `target/browser/`.
//!
//! It needs chromium and chromedriver, so it is ignored by default; run it
//! with `cargo test -p candor-serve --test browser -- --ignored` (`.ci/run`
//! does, with the other ignored tests). It starts `chromedriver` from the
//! PATH on a free local port and stops it after, or uses the WebDriver at
//! `$CANDOR_WEBDRIVER` if that is set.

use std::net::{SocketAddr, TcpListener};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use candor_agent::store::UserStore;
use candor_serve::{create_token, serve, Role, ServeConfig};
use fantoccini::wd::WebDriverCompatibleCommand;
use fantoccini::{Client, ClientBuilder, Locator};
use serde_json::{json, Value};

/// How long the page may take to show something: the agent plans and
/// explains in a debug build, on a busy machine.
const PATIENCE: Duration = Duration::from_secs(90);

/// The source labels the paper's explanation of state8 rests on.
const STATE8_LABELS: [&str; 6] = [
    "Given",
    "ConceptNet",
    "Given preference",
    "Given knowledge",
    "calendar",
    "Rule fired",
];

/// The person's preference the page teaches Candor and the caregiver then forgets.
const RIGHT_BEFORE: &str = "(prefers user (medicationBeforeActivityBy Levodopa 0))";

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
#[ignore = "needs chromium and chromedriver: cargo test -p candor-serve --test browser -- --ignored (.ci/run does)"]
async fn the_organizer_page_works_in_chromium() {
    let service = Service::start().await;
    let driver = WebDriver::find_or_start();
    let browser = Browser::open(&driver.url).await;
    let shots = screenshot_dir();

    // Without a token: the sign-in box and no data.
    browser.goto(&service.page("ada", "")).await;
    browser.visible("#sign-in").await;
    assert!(
        browser.hidden("#workspace").await,
        "data shown without a token"
    );
    assert_eq!(browser.count("#grid td").await, 0);
    browser.no_errors("the sign-in page").await;

    // A robot's token, given in the sign-in box.
    browser.fill("#token-input", &service.robot).await;
    browser.click("#sign-in-form button[type=submit]").await;
    let noon = r#"td[data-day="Wednesday"][data-slot="noon"]"#;
    browser.shows_pill(noon, "Levodopa").await;

    // The token in the address's fragment; the page wipes it from the address.
    browser.goto(&service.page("ada", &service.robot)).await;
    browser.shows_pill(noon, "Levodopa").await;
    let address = browser.client.current_url().await.expect("the address");
    assert!(
        !address.as_str().contains("token"),
        "the token stays in the address: {address}"
    );
    let label = browser.attr(noon, "aria-label").await;
    assert!(
        label.contains("Wednesday") && label.contains("Levodopa"),
        "cell label: {label}"
    );

    // A pause becomes a hesitation event; the hint comes back, its compartment outlined.
    let hint = browser
        .until("the first hint", |b| async move {
            b.text_of("#dialogue .turn.hint .words").await
        })
        .await;
    assert_eq!(hint, "Try removing a Levodopa from Wednesday.");
    browser.visible(&format!("{noon}.hinted")).await;
    assert!(browser.attr(noon, "aria-label").await.contains("hint"));
    browser.visible("#plan .current-plan").await;
    browser
        .save_screenshot(&shots.join("state8-hint.png"))
        .await;
    browser.fits_and_reads_well("1024x768").await;

    // "why?" gets an explanation that opens into its facts and their sources.
    browser.fill("#say-input", "why?").await;
    browser.click("#say-form button[type=submit]").await;
    browser.visible("#dialogue .turn.explanation").await;
    browser.click("#dialogue .turn.explanation summary").await;
    let labels: Vec<String> = browser
        .texts("#dialogue .turn.explanation .trace .source")
        .await;
    for wanted in STATE8_LABELS {
        assert!(
            labels.iter().any(|l| l == wanted),
            "no {wanted:?} fact among {labels:?}"
        );
    }
    let told = browser
        .style_of("#dialogue .trace .src-given", "border-top-style")
        .await;
    let inferred = browser
        .style_of("#dialogue .trace .src-rule-fired", "border-top-style")
        .await;
    assert_ne!(
        told, inferred,
        "a fact the robot inferred looks like one it was given"
    );
    browser
        .scroll_into_view("#dialogue .turn.explanation")
        .await;
    browser
        .save_screenshot(&shots.join("explanation.png"))
        .await;

    // Tapping the Levodopa out of Wednesday noon; after the next pause, the next hint.
    browser.click(&format!("{noon} button.pill")).await;
    browser
        .until("Wednesday noon emptied", |b| async move {
            (b.count(&format!("{noon} .pill")).await == 0).then_some(())
        })
        .await;
    // The next hint is about the plan's next step, putting a Levodopa in Wednesday morning.
    let morning = r#"td[data-day="Wednesday"][data-slot="morning"]"#;
    browser.visible(&format!("{morning}.hinted")).await;
    let hints = browser.texts("#dialogue .turn.hint .words").await;
    assert!(hints.len() >= 2, "one hint only: {hints:?}");
    assert_ne!(
        hints.last(),
        hints.first(),
        "the same hint again: {hints:?}"
    );

    // The person states a preference and confirms it: Candor keeps it.
    browser
        .fill(
            "#say-input",
            "I would rather take Levodopa right before my activity",
        )
        .await;
    browser.click("#say-form button[type=submit]").await;
    browser
        .visible("#dialogue .turn.confirm .answers button")
        .await;
    browser
        .click("#dialogue .turn.confirm .answers button:first-child")
        .await;
    browser
        .until("the plan under the new preference", |b| async move {
            b.text_of("#plan .current-plan pre")
                .await
                .filter(|t| t.contains("(preference beforeActivity 0)"))
        })
        .await;
    browser.no_errors("the robot's page").await;

    // A phone's width: the whole week still fits and reads.
    browser
        .client
        .set_window_size(390, 844)
        .await
        .expect("a phone-sized window");
    browser.visible(&format!("{morning} .add")).await;
    browser.fits_and_reads_well("390x844").await;
    browser.scroll_into_view("#organizer").await;
    browser.save_screenshot(&shots.join("phone.png")).await;
    browser
        .client
        .set_window_size(1024, 768)
        .await
        .expect("a 1024x768 window");

    // A caregiver's token: the preference with where it came from, then forgotten.
    browser.goto("about:blank").await;
    browser.goto(&service.page("ada", &service.caregiver)).await;
    let held = format!(
        r#"#preferences li[data-term="{}"]"#,
        RIGHT_BEFORE.replace('"', "\\\"")
    );
    let sentence = browser
        .until("the preference in the caregiver's list", |b| {
            let held = held.clone();
            async move { b.text_of(&format!("{held} .provenance")).await }
        })
        .await;
    assert!(
        sentence.contains("Levodopa") && sentence != RIGHT_BEFORE,
        "no sentence of where the preference came from: {sentence:?}"
    );
    let plan = browser
        .until("the caregiver's plan", |b| async move {
            b.text_of("#plan .current-plan pre").await
        })
        .await;
    assert!(
        plan.contains("(preference beforeActivity 0)"),
        "plan: {plan}"
    );
    browser.save_screenshot(&shots.join("caregiver.png")).await;

    browser.click(&format!("{held} button.forget")).await;
    browser.visible("#forget-dialog[open]").await;
    browser.click("#forget-confirm").await;
    browser
        .until("the preference gone from the list", |b| {
            let held = held.clone();
            async move { (b.count(&held).await == 0).then_some(()) }
        })
        .await;
    browser
        .until("a plan without the forgotten preference", |b| async move {
            b.text_of("#plan .current-plan pre")
                .await
                .filter(|t| !t.contains("(preference beforeActivity 0)"))
        })
        .await;
    browser.no_errors("the caregiver's page").await;

    // Another person's robot: an access error and no data.
    browser.goto("about:blank").await;
    browser.goto(&service.page("ada", &service.stranger)).await;
    let problem = browser
        .until("the access error", |b| async move {
            b.text_of("#problem").await
        })
        .await;
    assert!(problem.contains("Access refused"), "problem: {problem}");
    assert!(
        browser.hidden("#workspace").await,
        "the workspace is shown to a stranger"
    );
    assert_eq!(
        browser.count("#grid td").await,
        0,
        "compartments shown to a stranger"
    );
    assert_eq!(browser.count(".pill").await, 0, "pills shown to a stranger");
    let page = browser.client.source().await.expect("the page's source");
    assert!(
        !page.contains("Levodopa"),
        "a medication is shown to a stranger"
    );
    // The refused requests are logged by the browser as failed loads; nothing else may be.
    browser.no_errors_but_refusals("the stranger's page").await;

    browser.close().await;
    drop(driver);
    service.stop().await;
}

// --- the service ---------------------------------------------------------------

struct Service {
    addr: SocketAddr,
    robot: String,
    caregiver: String,
    stranger: String,
    stop: tokio::sync::oneshot::Sender<()>,
    done: tokio::task::JoinHandle<()>,
    _dir: tempfile::TempDir,
}

impl Service {
    /// `candor serve` in this process, on a free port, with the state8 case
    /// and tokens for ada's robot, ada's caregiver and bob's robot.
    async fn start() -> Service {
        let root = repository();
        let dir = tempfile::tempdir().expect("a temporary folder");
        let db = dir.path().join("users.db");
        let mut store = UserStore::open(&db).expect("the user database");
        let ada = vec!["ada".to_string()];
        let robot = create_token(&mut store, Role::Robot, &ada).expect("a robot token");
        let caregiver = create_token(&mut store, Role::Caregiver, &ada).expect("a caregiver token");
        let stranger =
            create_token(&mut store, Role::Robot, &["bob".to_string()]).expect("bob's robot token");
        drop(store);
        let config = ServeConfig {
            listen: "127.0.0.1:0".parse().expect("an address"),
            rosbridge: None,
            cases: vec![("state8".into(), root.join("scenarios/paper/state8.krf"))],
            upload_dir: dir.path().join("cases"),
            db,
            knowledge_dir: root.join("knowledge/pill-sorting"),
            workers: 1,
        };
        let (bound_tx, bound_rx) = tokio::sync::oneshot::channel();
        let (stop, stopped) = tokio::sync::oneshot::channel::<()>();
        let done = tokio::spawn(async move {
            let result = serve(
                config,
                move |bound| {
                    let _ = bound_tx.send(bound.listen);
                },
                async move {
                    let _ = stopped.await;
                },
            )
            .await;
            if let Err(error) = result {
                panic!("the service failed: {error}");
            }
        });
        let addr = bound_rx.await.expect("the service's address");
        Service {
            addr,
            robot,
            caregiver,
            stranger,
            stop,
            done,
            _dir: dir,
        }
    }

    /// The page's address for `person` on state8, with `token` in the fragment (if any).
    fn page(&self, person: &str, token: &str) -> String {
        let fragment = if token.is_empty() {
            String::new()
        } else {
            format!("#token={token}")
        };
        format!(
            "http://{}/?person={person}&case=state8{fragment}",
            self.addr
        )
    }

    async fn stop(self) {
        let _ = self.stop.send(());
        let _ = tokio::time::timeout(PATIENCE, self.done).await;
    }
}

fn repository() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// `target/browser/`, where the screenshots go.
fn screenshot_dir() -> PathBuf {
    let target = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("target"));
    let dir = target.join("browser");
    std::fs::create_dir_all(&dir).expect("target/browser");
    dir
}

/// Every shown text whose colour is below 4.5:1 against the first opaque
/// background behind it, as "text: ratio".
const CONTRAST_CHECK: &str = r#"
const channel = (c) => { c /= 255; return c <= 0.03928 ? c / 12.92 : Math.pow((c + 0.055) / 1.055, 2.4); };
const rgba = (s) => (s.match(/[\d.]+/g) || []).map(Number);
const luminance = ([r, g, b]) => 0.2126 * channel(r) + 0.7152 * channel(g) + 0.0722 * channel(b);
const background = (el) => {
  for (let e = el; e; e = e.parentElement) {
    const c = rgba(getComputedStyle(e).backgroundColor);
    if (c.length === 3 || (c.length === 4 && c[3] === 1)) return c;
  }
  return [255, 255, 255];
};
const poor = [];
const walker = document.createTreeWalker(document.body, NodeFilter.SHOW_TEXT);
for (let node = walker.nextNode(); node; node = walker.nextNode()) {
  const el = node.parentElement;
  if (!node.textContent.trim() || !el || !el.checkVisibility() || el.closest(".visually-hidden")) continue;
  const rect = el.getBoundingClientRect();
  if (rect.width <= 1 || rect.height <= 1) continue;
  const style = getComputedStyle(el);
  const fg = luminance(rgba(style.color)), bg = luminance(background(el));
  const ratio = (Math.max(fg, bg) + 0.05) / (Math.min(fg, bg) + 0.05);
  const disabled = el.closest("button:disabled");
  if (ratio < 4.5 && !disabled) poor.push(`${node.textContent.trim().slice(0, 40)}: ${ratio.toFixed(2)}`);
}
return poor;
"#;

// --- the WebDriver -------------------------------------------------------------

struct WebDriver {
    url: String,
    child: Option<Child>,
}

impl WebDriver {
    /// The WebDriver at `$CANDOR_WEBDRIVER`, or a chromedriver started on a free port.
    fn find_or_start() -> WebDriver {
        if let Ok(url) = std::env::var("CANDOR_WEBDRIVER") {
            return WebDriver { url, child: None };
        }
        let port = TcpListener::bind("127.0.0.1:0")
            .and_then(|l| l.local_addr())
            .expect("a free port")
            .port();
        let child = Command::new("chromedriver")
            .arg(format!("--port={port}"))
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("chromedriver on the PATH (apt-get install chromium chromium-driver), or CANDOR_WEBDRIVER");
        let deadline = Instant::now() + Duration::from_secs(30);
        while std::net::TcpStream::connect(("127.0.0.1", port)).is_err() {
            assert!(
                Instant::now() < deadline,
                "chromedriver did not listen on port {port}"
            );
            std::thread::sleep(Duration::from_millis(100));
        }
        WebDriver {
            url: format!("http://127.0.0.1:{port}"),
            child: Some(child),
        }
    }
}

impl Drop for WebDriver {
    fn drop(&mut self) {
        if let Some(child) = &mut self.child {
            let _ = child.kill();
            let _ = child.wait();
        }
    }
}

/// Chromium's log since the last read: chromedriver's `se/log` command.
#[derive(Debug)]
struct BrowserLog;

impl WebDriverCompatibleCommand for BrowserLog {
    fn endpoint(
        &self,
        base: &url::Url,
        session: Option<&str>,
    ) -> Result<url::Url, url::ParseError> {
        base.join(&format!("session/{}/se/log", session.unwrap_or_default()))
    }

    fn method_and_body(&self, _: &url::Url) -> (http::Method, Option<String>) {
        (
            http::Method::POST,
            Some(json!({"type": "browser"}).to_string()),
        )
    }
}

struct Browser {
    client: Client,
}

impl Browser {
    /// Headless Chromium at 1024x768, logging everything the page logs.
    async fn open(webdriver: &str) -> Browser {
        let capabilities = json!({
            "goog:chromeOptions": {
                "args": ["--headless=new", "--no-sandbox", "--disable-gpu",
                         "--disable-dev-shm-usage", "--window-size=1024,768"]
            },
            "goog:loggingPrefs": {"browser": "ALL"}
        });
        let Value::Object(capabilities) = capabilities else {
            unreachable!("a JSON object")
        };
        let client = ClientBuilder::new(hyper_util::client::legacy::connect::HttpConnector::new())
            .capabilities(capabilities)
            .connect(webdriver)
            .await
            .unwrap_or_else(|e| {
                panic!("no browser session from the WebDriver at {webdriver}: {e}")
            });
        Browser { client }
    }

    async fn close(self) {
        let _ = self.client.close().await;
    }

    async fn goto(&self, url: &str) {
        self.client
            .goto(url)
            .await
            .unwrap_or_else(|e| panic!("cannot open {url}: {e}"));
    }

    /// Polls `probe` until it gives a value, failing after PATIENCE with `what`.
    async fn until<'a, T, F, Fut>(&'a self, what: &str, probe: F) -> T
    where
        F: Fn(&'a Browser) -> Fut,
        Fut: std::future::Future<Output = Option<T>>,
    {
        let deadline = Instant::now() + PATIENCE;
        loop {
            if let Some(found) = probe(self).await {
                return found;
            }
            if Instant::now() > deadline {
                let shot = screenshot_dir().join("failure.png");
                self.save_screenshot(&shot).await;
                let problem = self.text_of("#problem").await.unwrap_or_default();
                let dialogue = self.texts("#dialogue .turn").await;
                panic!(
                    "waited {PATIENCE:?} for {what} (see {}); the page's problem: {problem:?}; the conversation: {dialogue:?}",
                    shot.display()
                );
            }
            tokio::time::sleep(Duration::from_millis(200)).await;
        }
    }

    /// Waits until the compartment `cell` shows a token of `med`.
    async fn shows_pill(&self, cell: &str, med: &str) {
        self.until(&format!("a {med} in {cell}"), |b| async move {
            let pill = b
                .client
                .find(Locator::Css(&format!("{cell} .pill")))
                .await
                .ok()?;
            pill.attr("title").await.ok().flatten().filter(|t| t == med)
        })
        .await;
    }

    /// Waits until `css` matches a displayed element.
    async fn visible(&self, css: &str) {
        self.until(&format!("{css} to be shown"), |b| async move {
            let found = b.client.find(Locator::Css(css)).await.ok()?;
            found.is_displayed().await.ok()?.then_some(())
        })
        .await;
    }

    async fn hidden(&self, css: &str) -> bool {
        match self.client.find(Locator::Css(css)).await {
            Ok(found) => !found.is_displayed().await.unwrap_or(false),
            Err(_) => true,
        }
    }

    async fn count(&self, css: &str) -> usize {
        self.client
            .find_all(Locator::Css(css))
            .await
            .map_or(0, |all| all.len())
    }

    /// The text of the last element `css` matches, if it has any.
    async fn text_of(&self, css: &str) -> Option<String> {
        let all = self.client.find_all(Locator::Css(css)).await.ok()?;
        let text = all.last()?.text().await.ok()?;
        (!text.trim().is_empty()).then(|| text.trim().to_owned())
    }

    async fn texts(&self, css: &str) -> Vec<String> {
        let mut out = Vec::new();
        for found in self
            .client
            .find_all(Locator::Css(css))
            .await
            .unwrap_or_default()
        {
            out.push(found.text().await.unwrap_or_default().trim().to_owned());
        }
        out
    }

    /// The attribute `name` of the element `css` matches, once it has one
    /// (the page redraws the grid as the robot acts).
    async fn attr(&self, css: &str, name: &str) -> String {
        self.until(&format!("the {name} of {css}"), |b| async move {
            let found = b.client.find(Locator::Css(css)).await.ok()?;
            found
                .attr(name)
                .await
                .ok()
                .flatten()
                .filter(|v| !v.is_empty())
        })
        .await
    }

    async fn style_of(&self, css: &str, property: &str) -> String {
        let found = self.element(css).await;
        found
            .css_value(property)
            .await
            .unwrap_or_else(|e| panic!("no {property} of {css}: {e}"))
    }

    /// The element `css` matches; fails the test if there is none.
    async fn element(&self, css: &str) -> fantoccini::elements::Element {
        self.client
            .find(Locator::Css(css))
            .await
            .unwrap_or_else(|e| panic!("no {css}: {e}"))
    }

    async fn click(&self, css: &str) {
        self.visible(css).await;
        let found = self.element(css).await;
        found
            .click()
            .await
            .unwrap_or_else(|e| panic!("cannot click {css}: {e}"));
    }

    async fn fill(&self, css: &str, text: &str) {
        self.visible(css).await;
        let found = self.element(css).await;
        found
            .clear()
            .await
            .unwrap_or_else(|e| panic!("cannot clear {css}: {e}"));
        found
            .send_keys(text)
            .await
            .unwrap_or_else(|e| panic!("cannot type into {css}: {e}"));
    }

    async fn scroll_into_view(&self, css: &str) {
        let found = self.element(css).await;
        let element = serde_json::to_value(&found).expect("an element reference");
        self.client
            .execute(
                "arguments[0].scrollIntoView({block: 'start'});",
                vec![element],
            )
            .await
            .unwrap_or_else(|e| panic!("cannot scroll to {css}: {e}"));
    }

    async fn save_screenshot(&self, path: &Path) {
        let png = self.client.screenshot().await.expect("a screenshot");
        std::fs::write(path, png)
            .unwrap_or_else(|e| panic!("cannot write {}: {e}", path.display()));
    }

    /// Fails if the page is wider than the window, or if any text is below
    /// WCAG AA contrast (4.5:1) against the background it sits on.
    async fn fits_and_reads_well(&self, window: &str) {
        // The page, and the week's grid within it, need no sideways scrolling.
        let overflow = self
            .client
            .execute(
                "const grid = document.querySelector('.grid-scroll');
                 return Math.max(document.documentElement.scrollWidth - window.innerWidth,
                                 grid.scrollWidth - grid.clientWidth);",
                vec![],
            )
            .await
            .expect("the page's width");
        assert!(
            overflow.as_f64().unwrap_or(0.0) <= 0.0,
            "at {window} the page is {overflow}px too wide"
        );
        let poor = self
            .client
            .execute(CONTRAST_CHECK, vec![])
            .await
            .expect("the contrast check");
        assert_eq!(poor, json!([]), "text below AA contrast at {window}");
    }

    /// The browser's log entries since the last read, as (level, source, message).
    async fn log(&self) -> Vec<(String, String, String)> {
        let entries = self
            .client
            .issue_cmd(BrowserLog)
            .await
            .expect("the browser's log");
        entries
            .as_array()
            .into_iter()
            .flatten()
            .map(|e| {
                let field = |name: &str| e[name].as_str().unwrap_or_default().to_owned();
                (field("level"), field("source"), field("message"))
            })
            .collect()
    }

    /// Fails on any error in the browser's log since the last read.
    async fn no_errors(&self, when: &str) {
        let errors: Vec<_> = self
            .log()
            .await
            .into_iter()
            .filter(|(level, ..)| level == "SEVERE")
            .collect();
        assert!(
            errors.is_empty(),
            "errors in the browser's log on {when}: {errors:?}"
        );
    }

    /// As `no_errors`, but the browser's own note of a request refused
    /// with 403 (the page shows it as an access error) is expected.
    async fn no_errors_but_refusals(&self, when: &str) {
        let entries = self.log().await;
        let refused = entries
            .iter()
            .filter(|(level, source, message)| {
                level == "SEVERE" && source == "network" && message.contains("403")
            })
            .count();
        assert!(refused > 0, "no refused request on {when}: {entries:?}");
        let errors: Vec<_> = entries
            .into_iter()
            .filter(|(level, source, message)| {
                level == "SEVERE" && !(source == "network" && message.contains("403"))
            })
            .collect();
        assert!(
            errors.is_empty(),
            "errors in the browser's log on {when}: {errors:?}"
        );
    }
}

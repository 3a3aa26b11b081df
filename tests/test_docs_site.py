"""The built docs site (``site/``, from ``bash scripts/docs.sh``), opened in headless Chromium.

Every page of the site is loaded in the browser: each env page must show its title and both
pictures of its model (loaded, with their real size); every link of every page, as the browser
resolves it, must reach a file of the site and, where it names one, an anchor of that page.

These tests carry the ``docs`` marker: ``scripts/docs.sh`` runs them after building the site
(``scripts/test.sh`` leaves them out, as it builds no site).
"""

from __future__ import annotations

import functools
import http.server
import json
import os
import re
import shutil
import subprocess
import threading
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote, urldefrag, urlparse

import pytest

pytestmark = pytest.mark.docs

ROOT = Path(__file__).resolve().parents[1]
SITE = ROOT / "site"
CHECK_PAGE = "__check__.html"

HARNESS = """<!doctype html><html><body><iframe id="page" width="1280" height="2000"></iframe><script>
const pages = %s;
const frame = document.getElementById("page");
function visit(url) {
  return new Promise(done => {
    frame.onload = async () => {
      const doc = frame.contentDocument;
      const images = [...doc.querySelectorAll("article img")];
      await Promise.all(images.map(i => i.complete ? null : new Promise(r => { i.onload = i.onerror = r; })));
      done({url, title: (doc.querySelector("article h1") || {}).textContent || null,
            images: images.map(i => ({src: i.getAttribute("src"), width: i.naturalWidth,
                                       height: i.naturalHeight})),
            links: [...doc.querySelectorAll("a[href]")].map(a => a.href)});
    };
    frame.src = url;
  });
}
(async () => {
  const out = [];
  for (const page of pages) out.push(await visit(page));
  const pre = document.createElement("pre");
  pre.id = "result";
  pre.textContent = JSON.stringify(out);
  document.body.appendChild(pre);
})();
</script></body></html>"""


class _Ids(HTMLParser):
    def __init__(self) -> None:
        super().__init__()
        self.ids: set[str] = set()

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        for name, value in attrs:
            if name in ("id", "name") and value:
                self.ids.add(value)


@functools.cache
def _ids(path: Path) -> frozenset[str]:
    parser = _Ids()
    parser.feed(path.read_text(encoding="utf-8"))
    return frozenset(parser.ids)


def _chromium() -> str:
    found = os.environ.get("CHROMIUM") or shutil.which("chromium") or shutil.which("chromium-browser")
    if not found:
        pytest.fail("no chromium on PATH: scripts/docs.sh installs Debian's chromium package")
    return found


@pytest.fixture(scope="module")
def visits() -> list[dict]:
    """Every page of the site, as headless Chromium renders it."""
    if not (SITE / "index.html").exists():
        pytest.fail(f"{SITE} has no built site: run bash scripts/docs.sh")
    pages = sorted(p.relative_to(SITE).as_posix() for p in SITE.rglob("*.html")
                   if p.name != "404.html" and "assets" not in p.parts)

    class Handler(http.server.SimpleHTTPRequestHandler):
        def __init__(self, *args, **kwargs):
            super().__init__(*args, directory=str(SITE), **kwargs)

        def do_GET(self):  # noqa: N802 (the http.server name)
            if self.path == "/" + CHECK_PAGE:
                body = (HARNESS % json.dumps(["/" + p for p in pages])).encode()
                self.send_response(200)
                self.send_header("Content-Type", "text/html")
                self.send_header("Content-Length", str(len(body)))
                self.end_headers()
                self.wfile.write(body)
            else:
                super().do_GET()

        def log_message(self, *args):
            pass

    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), Handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    try:
        url = f"http://127.0.0.1:{server.server_address[1]}/{CHECK_PAGE}"
        done = subprocess.run(
            [_chromium(), "--headless", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
             "--virtual-time-budget=120000", "--dump-dom", url],
            capture_output=True, text=True, timeout=300)
    finally:
        server.shutdown()
    found = re.search(r'<pre id="result">(.*?)</pre>', done.stdout, re.S)
    assert found, f"the check page did not finish in Chromium: {done.stderr[-2000:]}"
    out = json.loads(found.group(1).replace("&lt;", "<").replace("&gt;", ">").replace("&amp;", "&"))
    assert len(out) == len(pages)
    return out


def test_every_env_page_renders_with_its_pictures(visits: list[dict]) -> None:
    env_pages = [v for v in visits if re.fullmatch(r"/envs/(?!index)[\w-]+\.html", urlparse(v["url"]).path)]
    index = (ROOT / "docs" / "envs" / "index.md").read_text()
    assert len(env_pages) == len(re.findall(r"\]\([\w-]+\.md\)", index)) >= 20
    for visit in env_pages:
        assert visit["title"], f"{visit['url']} shows no title"
        assert len(visit["images"]) == 2, f"{visit['url']}: {visit['images']}"
        for image in visit["images"]:
            assert (image["width"], image["height"]) == (480, 360), f"{visit['url']}: {image}"


def test_no_link_is_broken(visits: list[dict]) -> None:
    broken = []
    for visit in visits:
        origin = urlparse(visit["url"]).netloc
        for link in visit["links"]:
            parsed = urlparse(link)
            if parsed.scheme not in ("http", "https") or parsed.netloc != origin:
                continue  # outside the site (the site links nothing outside, but a page may)
            target, anchor = urldefrag(link)
            path = SITE / unquote(urlparse(target).path).lstrip("/")
            if path.is_dir():
                path = path / "index.html"
            if not path.is_file():
                broken.append(f"{visit['url']} -> {link} (no such file)")
            elif anchor and path.suffix == ".html" and unquote(anchor) not in _ids(path):
                broken.append(f"{visit['url']} -> {link} (no such anchor)")
    assert not broken, "\n".join(broken[:40])

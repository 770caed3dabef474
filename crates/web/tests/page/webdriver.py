"""A small WebDriver client (the W3C protocol over HTTP, standard library
only) driving headless Chromium through chromedriver."""

import base64
import json
import os
import socket
import subprocess
import time
import urllib.error
import urllib.request

CHROMIUM = os.environ.get("CHROMIUM", "/usr/bin/chromium")
CHROMEDRIVER = os.environ.get("CHROMEDRIVER", "/usr/bin/chromedriver")

# WebGPU on SwiftShader, headless, with a canvas that draws.
WEBGPU_ARGS = [
    "--headless=new",
    "--no-sandbox",
    "--enable-unsafe-webgpu",
    "--enable-features=Vulkan",
    "--use-vulkan=swiftshader",
    "--use-angle=swiftshader",
    "--window-size=1400,1000",
]
# The same browser without WebGPU.
NO_WEBGPU_ARGS = [a for a in WEBGPU_ARGS if a != "--enable-unsafe-webgpu"] + [
    "--disable-features=Vulkan,WebGPU",
]


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class WebDriverError(RuntimeError):
    pass


class Browser:
    def __init__(self, args):
        self.port = free_port()
        self.driver = subprocess.Popen(
            [CHROMEDRIVER, f"--port={self.port}"],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        deadline = time.time() + 30
        while True:
            try:
                self._call("GET", "/status")
                break
            except (OSError, WebDriverError):
                if time.time() > deadline:
                    raise WebDriverError("chromedriver did not start")
                time.sleep(0.2)
        caps = {
            "capabilities": {
                "alwaysMatch": {
                    "browserName": "chrome",
                    "goog:chromeOptions": {"binary": CHROMIUM, "args": args},
                    "goog:loggingPrefs": {"browser": "ALL"},
                }
            }
        }
        self.session = self._call("POST", "/session", caps)["sessionId"]

    def _call(self, method, path, body=None):
        data = None if body is None else json.dumps(body).encode()
        request = urllib.request.Request(
            f"http://127.0.0.1:{self.port}{path}",
            data=data,
            method=method,
            headers={"Content-Type": "application/json"},
        )
        try:
            with urllib.request.urlopen(request, timeout=300) as response:
                return json.loads(response.read())["value"]
        except urllib.error.HTTPError as e:
            raise WebDriverError(f"{method} {path}: {e.read().decode(errors='replace')}")

    def _session(self, method, path, body=None):
        return self._call(method, f"/session/{self.session}{path}", body)

    def get(self, url):
        self._session("POST", "/url", {"url": url})

    def run(self, script, *args):
        return self._session("POST", "/execute/sync", {"script": script, "args": list(args)})

    def find(self, css):
        found = self._session("POST", "/element", {"using": "css selector", "value": css})
        return next(iter(found.values()))

    def send_keys(self, css, text):
        self._session("POST", f"/element/{self.find(css)}/value", {"text": text})

    def element_png(self, css):
        return base64.b64decode(self._session("GET", f"/element/{self.find(css)}/screenshot"))

    def wait_for(self, script, timeout, what):
        """Polls `script` (a function body returning a value) until truthy."""
        deadline = time.time() + timeout
        while True:
            value = self.run(script)
            if value:
                return value
            if time.time() > deadline:
                state = self.run("return JSON.stringify(window.raygate ?? null)")
                problem = self.run(
                    "const p = document.getElementById('problem'); return p && !p.hidden ? p.textContent : null"
                )
                raise AssertionError(f"timed out after {timeout} s waiting for {what}; state {state}; problem {problem}")
            time.sleep(0.25)

    def close(self):
        try:
            self._session("DELETE", "")
        except Exception:
            pass
        self.driver.terminate()
        self.driver.wait(10)

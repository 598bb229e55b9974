"""Regenerate docs/notebook-widget-browser.png: the live widget as a browser shows it, in JupyterLab.

This is a real browser session, not the widget's own frame: a JupyterLab server runs a notebook
whose one cell makes ``tiler.widget(...)``; headless Chromium (driven by Playwright) opens it,
runs the cell, drags across the frame with the mouse and moves the t slider, and the widget's
output area is photographed. It needs what users of the widget have (``pip install '.[notebook]'``)
plus ``pip install jupyterlab playwright`` and a Chromium (``apt-get install chromium``; Playwright's
own browser download is not needed). Run from the repository root:
``python3 scripts/widget_screenshot.py [--chromium /usr/bin/chromium]``.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import socket
import subprocess
import sys
import tempfile
import time
import urllib.request
from pathlib import Path

OUT = Path(__file__).resolve().parents[1] / "docs" / "notebook-widget-browser.png"

CELL = """import tiler
w = tiler.widget(tiler.Scene(source="fish", target="bird", p=4, q=5, symmetry="kaleidoscope", size=(420, 420)))
w"""


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _notebook(folder: Path) -> Path:
    nb = {
        "cells": [{"cell_type": "code", "execution_count": None, "id": "widget", "metadata": {}, "outputs": [],
                   "source": CELL}],
        "metadata": {"kernelspec": {"display_name": "Python 3", "language": "python", "name": "python3"}},
        "nbformat": 4, "nbformat_minor": 5,
    }
    path = folder / "widget.ipynb"
    path.write_text(json.dumps(nb), encoding="utf-8")
    return path


def _wait_for(url: str, seconds: float) -> None:
    end = time.time() + seconds
    while time.time() < end:
        try:
            with urllib.request.urlopen(url, timeout=2):
                return
        except OSError:
            time.sleep(0.5)
    raise RuntimeError(f"JupyterLab did not answer at {url} within {seconds:.0f} s")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--chromium", default=shutil.which("chromium") or "/usr/bin/chromium")
    parser.add_argument("--out", type=Path, default=OUT)
    args = parser.parse_args()
    from playwright.sync_api import sync_playwright

    port, token = _free_port(), "tiler-shot"
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        _notebook(folder)
        env = dict(os.environ, JUPYTER_CONFIG_DIR=str(folder / "cfg"), JUPYTER_RUNTIME_DIR=str(folder / "rt"))
        log = open(folder / "server.log", "w")  # noqa: SIM115 (closed with the folder)
        server = subprocess.Popen(
            [sys.executable, "-m", "jupyter", "lab", "--no-browser", f"--port={port}", f"--IdentityProvider.token={token}",
             f"--ServerApp.root_dir={folder}", "--ServerApp.open_browser=False", "--allow-root"],
            env=env, stdout=subprocess.DEVNULL, stderr=log,
        )
        try:
            try:
                _wait_for(f"http://127.0.0.1:{port}/api?token={token}", 90)
            except RuntimeError:
                log.flush()
                print((folder / "server.log").read_text(encoding="utf-8")[-2000:], file=sys.stderr)
                raise
            with sync_playwright() as pw:
                browser = pw.chromium.launch(executable_path=args.chromium, args=["--no-sandbox"])
                page = browser.new_page(viewport={"width": 900, "height": 900}, device_scale_factor=1)
                page.goto(f"http://127.0.0.1:{port}/lab/tree/widget.ipynb?token={token}&reset")
                page.wait_for_selector(".jp-Notebook .jp-Cell", timeout=120_000)
                page.wait_for_selector(".jp-Notebook-ExecutionIndicator[data-status='idle'], .jp-Toolbar-kernelStatus", timeout=120_000)
                time.sleep(3)  # the kernel starting
                page.click(".jp-Cell .jp-InputArea-editor")
                page.keyboard.press("Shift+Enter")
                frame = page.wait_for_selector(".jp-OutputArea-output img, .jp-OutputArea-output canvas", timeout=180_000)
                time.sleep(4)
                box = frame.bounding_box()
                cx, cy = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
                page.mouse.move(cx, cy)
                page.mouse.down()
                for k in range(1, 11):
                    page.mouse.move(cx + 6 * k, cy - 4 * k)
                    time.sleep(0.1)
                page.mouse.up()
                slider = page.query_selector(".jp-OutputArea-output .widget-slider .noUi-handle, .jp-OutputArea-output input[type=range]")
                if slider is not None:
                    sb = slider.bounding_box()
                    page.mouse.move(sb["x"] + sb["width"] / 2, sb["y"] + sb["height"] / 2)
                    page.mouse.down()
                    page.mouse.move(sb["x"] + 45, sb["y"] + sb["height"] / 2, steps=8)
                    page.mouse.up()
                time.sleep(5)  # frames rendered on the kernel side and streamed back
                area = page.query_selector(".jp-Cell .jp-OutputArea")
                args.out.parent.mkdir(parents=True, exist_ok=True)
                area.screenshot(path=str(args.out))
                browser.close()
        finally:
            server.terminate()
            try:
                server.wait(timeout=20)
            except subprocess.TimeoutExpired:
                server.kill()
            log.close()
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

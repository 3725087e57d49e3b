// Drives a Snakemake HTML report the way a reader does, for tests/test_report.py, which
// appends this script to a copy of the report (with __TARGETS__ replaced by a JSON list of
// [category, subcategory] pairs) and loads it in headless Chromium.
//
// For every pair: the home button, then the category and the subcategory in the menu, by
// their text; then, for every row of its results table, the eye button (the figure in the
// content area, where the report displays the file; other files, a GIF among them, get a
// download link instead, which is not followed) and the info button, whose panel holds the
// caption ("Description").  It records, per row, the panel's path, the caption's text, the
// file shown or the start of the download link, and the page's text on the home view (the
// workflow's description).  At the end it shows the first pair's first result (the screenshot) and puts
// the record, as JSON, into a hidden pre element (id report-test-log) for --dump-dom.
(function () {
  "use strict";
  const TARGETS = __TARGETS__;
  const record = { home: null, results: [], error: null };
  const sleep = (ms) => new Promise((resolve) => setTimeout(resolve, ms));
  const linkByText = (text) =>
    Array.from(document.querySelectorAll("a")).find((a) => a.textContent.trim() === text);

  async function waitFor(find, what) {
    for (let i = 0; i < 200; i++) {
      const found = find();
      if (found) return found;
      await sleep(50);
    }
    throw new Error("not found in the page: " + what);
  }
  async function click(text) {
    (await waitFor(() => linkByText(text), "a link '" + text + "'")).click();
    await sleep(150);
  }
  async function home() {
    (await waitFor(() => document.querySelector("nav ol li a"), "the home button")).click();
    await sleep(150);
  }
  async function openSubcategory(category, subcategory) {
    await home();
    await click(category);
    // a category with one subcategory opens it at once
    if (linkByText(subcategory)) await click(subcategory);
    return await waitFor(() => {
      const rows = document.querySelectorAll("table tbody tr");
      return rows.length ? rows : null;
    }, "the results of " + category + " / " + subcategory);
  }
  async function showRow(row) {
    const buttons = row.querySelectorAll("td:last-child a");
    const eye = buttons[0], info = buttons[buttons.length - 1];
    const href = eye.getAttribute("href");
    if (href === "#") {  // else a download link (files the report does not display)
      eye.click();
      await sleep(150);
    }
    info.click();
    await sleep(150);
    const caption = await waitFor(() => document.querySelector("li.prose"), "a Description");
    const crumbs = document.querySelectorAll("nav ol li");
    const shown = Array.from(document.querySelectorAll("img"))
      .map((img) => (/;filename=([^;]+);/.exec(img.getAttribute("src") || "") || [])[1])
      .filter((name) => name && name !== "logo.svg");
    return {
      path: crumbs[crumbs.length - 2].textContent.trim(),
      caption: caption.textContent,
      shown: shown,
      download: href === "#" ? null : href.slice(0, 40),
    };
  }
  async function main() {
    await waitFor(() => linkByText("Workflow"), "the report's menu");
    await home();
    record.home = document.body.innerText;
    for (const [category, subcategory] of TARGETS) {
      const n = (await openSubcategory(category, subcategory)).length;
      for (let i = 0; i < n; i++) {
        const rows = await openSubcategory(category, subcategory);
        const seen = await showRow(rows[i]);
        record.results.push(Object.assign({ category: category, subcategory: subcategory }, seen));
      }
    }
    const rows = await openSubcategory(TARGETS[0][0], TARGETS[0][1]);
    await showRow(rows[0]);
  }
  function finish() {
    const pre = document.createElement("pre");
    pre.id = "report-test-log";
    pre.style.display = "none";
    pre.textContent = JSON.stringify(record);
    document.body.appendChild(pre);
  }
  window.addEventListener("load", () => {
    main().then(finish, (e) => {
      record.error = String((e && e.stack) || e);
      finish();
    });
  });
})();

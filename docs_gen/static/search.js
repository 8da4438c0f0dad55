// Client-side search over the index in search-index.js (window.XABSL_SEARCH_INDEX: entries
// {n: name, k: kind, u: root-relative url, d: description, c: context}). Plain JS, no build step.
(function () {
  "use strict";
  var index = window.XABSL_SEARCH_INDEX || [];
  var root = document.body.getAttribute("data-root") || "";

  /** Entries matching every word of the query, best first (name prefix, name, description). */
  function search(query, limit) {
    var words = query.toLowerCase().split(/\s+/).filter(Boolean);
    if (!words.length) return [];
    var scored = [];
    for (var i = 0; i < index.length; i++) {
      var e = index[i];
      var name = e.n.toLowerCase();
      var hay = name + " " + (e.c || "").toLowerCase() + " " + (e.d || "").toLowerCase() + " " + e.k;
      var score = 0, ok = true;
      for (var j = 0; j < words.length; j++) {
        var w = words[j];
        if (name.indexOf(w) === 0) score += 3;
        else if (name.indexOf(w) >= 0) score += 2;
        else if (hay.indexOf(w) >= 0) score += 1;
        else { ok = false; break; }
      }
      if (ok) scored.push([score, i]);
    }
    scored.sort(function (a, b) { return b[0] - a[0] || a[1] - b[1]; });
    return scored.slice(0, limit).map(function (s) { return index[s[1]]; });
  }

  function item(e) {
    var li = document.createElement("li");
    var a = document.createElement("a");
    a.href = root + e.u;
    a.textContent = e.c ? e.c + " / " + e.n : e.n;
    li.appendChild(a);
    var kind = document.createElement("span");
    kind.className = "search-kind";
    kind.textContent = e.k;
    li.appendChild(kind);
    if (e.d) li.title = e.d;
    return li;
  }

  function fill(list, entries) {
    while (list.firstChild) list.removeChild(list.firstChild);
    entries.forEach(function (e) { list.appendChild(item(e)); });
  }

  var box = document.getElementById("search-box");
  var results = document.getElementById("search-results");
  if (box && results) {
    var active = -1;
    box.addEventListener("input", function () {
      var found = search(box.value, 15);
      fill(results, found);
      results.hidden = found.length === 0;
      active = -1;
    });
    box.addEventListener("keydown", function (ev) {
      var items = results.children;
      if (ev.key === "ArrowDown" || ev.key === "ArrowUp") {
        if (!items.length) return;
        if (active >= 0) items[active].classList.remove("active");
        active = (active + (ev.key === "ArrowDown" ? 1 : items.length - 1)) % items.length;
        items[active].classList.add("active");
        ev.preventDefault();
      } else if (ev.key === "Enter" && items.length) {
        window.location.href = items[Math.max(active, 0)].firstChild.href;
        ev.preventDefault();
      } else if (ev.key === "Escape") {
        results.hidden = true;
      }
    });
    document.addEventListener("click", function (ev) {
      if (!results.contains(ev.target) && ev.target !== box) results.hidden = true;
    });
  }

  var page = document.getElementById("search-page-results");
  if (page) {
    var q = new URLSearchParams(window.location.search).get("q") || "";
    if (box) box.value = q;
    fill(page, search(q, 200));
  }
})();

// Mark the menu entry of the current page.
(function () {
  "use strict";
  var here = window.location.href.split("#")[0];
  var links = document.querySelectorAll(".menu a");
  for (var i = 0; i < links.length; i++) {
    if (links[i].href === here) links[i].parentNode.classList.add("current");
  }
})();

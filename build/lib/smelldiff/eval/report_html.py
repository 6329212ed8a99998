"""A self-contained HTML page from a report's Markdown index (the demo's ``index.md``): headings,
nested bullet lists and links; every PNG or GIF a link points to is embedded as a data URI, so the
page opens anywhere without its folder. Only the Markdown the reports write is understood."""

from __future__ import annotations

import base64
import html
import re
from pathlib import Path

LINK = re.compile(r"\[([^\]]+)\]\(([^)]+)\)")
IMAGE_TYPES = {".png": "image/png", ".gif": "image/gif"}
# After load, the page records on <body> how many figures it has and how many failed to decode, so a
# headless browser's DOM dump tells whether every figure rendered.
CHECK = ("<script>window.addEventListener('load',function(){var i=document.images,b=0;"
         "for(var k=0;k<i.length;k++){if(!i[k].complete||i[k].naturalWidth===0){b++;}}"
         "document.body.dataset.figures=i.length;document.body.dataset.broken=b;});</script>")
STYLE = ("body{font-family:system-ui,sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222}"
         "img{max-width:100%;border:1px solid #ddd;margin:.4em 0}code{background:#f4f4f4;padding:0 .2em}"
         "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:.2em .5em}")


def _inline(text: str, base: Path) -> str:
    out, last = [], 0
    for m in LINK.finditer(text):
        out.append(html.escape(text[last:m.start()]))
        label, target = m.group(1), m.group(2)
        path = base / target
        kind = IMAGE_TYPES.get(path.suffix.lower())
        if kind and path.exists():
            data = base64.b64encode(path.read_bytes()).decode()
            out.append(f'<figure><img alt="{html.escape(label)}" src="data:{kind};base64,{data}">'
                       f"<figcaption>{html.escape(label)}</figcaption></figure>")
        else:
            out.append(f'<a href="{html.escape(target)}">{html.escape(label)}</a>')
        last = m.end()
    out.append(html.escape(text[last:]))
    return re.sub(r"`([^`]+)`", r"<code>\1</code>", "".join(out))


def markdown_to_html(markdown: str, base: Path, title: str = "report") -> str:
    """The page for ``markdown`` whose relative links resolve against ``base``."""
    body, depth = [], 0
    for line in markdown.splitlines():
        m = re.match(r"^( *)- (.*)$", line)
        level = len(m.group(1)) // 2 + 1 if m else 0
        while depth > level:
            body.append("</ul>")
            depth -= 1
        if m:
            while depth < level:
                body.append("<ul>")
                depth += 1
            body.append(f"<li>{_inline(m.group(2), base)}</li>")
        elif h := re.match(r"^(#{1,6}) (.*)$", line):
            n = len(h.group(1))
            body.append(f"<h{n}>{_inline(h.group(2), base)}</h{n}>")
        elif line.strip():
            body.append(f"<p>{_inline(line, base)}</p>")
    body += ["</ul>"] * depth
    return (f"<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{html.escape(title)}</title>"
            f"<style>{STYLE}</style>{CHECK}</head><body>\n" + "\n".join(body) + "\n</body></html>\n")


def write_html(index_md: Path) -> Path:
    """Write ``index.html`` beside ``index_md``."""
    index_md = Path(index_md)
    out = index_md.with_suffix(".html")
    out.write_text(markdown_to_html(index_md.read_text(), index_md.parent, "SmellDiffusion demo report"))
    return out

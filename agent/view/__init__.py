"""The episode viewer: a local, read-only web page for a run folder, a trace or a bench folder.

`sources` finds the traces and bench files under the folder it is given, `state` turns
a trace up to any step into the JSON the page draws (facts from `agent.replay`, the rest
from `agent.trace_story`), `server` serves the page, the state and a live feed, and
`static/` holds the page itself (plain HTML, CSS and JavaScript; nothing from outside).
"""

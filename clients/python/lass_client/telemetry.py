"""A run's live telemetry WebSocket as a plain iterator of frames.

Debian 12's websockets (10.4) has only the asyncio client, so a daemon thread runs the
connection on an event loop of its own and hands each frame to the iterator through a queue.
The thread reads as fast as the server sends, whatever the caller does with a frame, so a slow
consumer holds frames in memory here rather than falling behind the server's `--ws-max-lag`
(which closes a lagging client with 1013)."""
import asyncio
import json
import queue
import threading

import websockets

from .errors import LassError

_DONE = object()


class TelemetryClosed(Exception):
    """The WebSocket closed before the `end` frame: `code` and `reason` of the close (1013: the
    client fell too far behind; 1012: the server is stopping)."""

    def __init__(self, code, reason):
        self.code, self.reason = code, reason
        super().__init__(f"telemetry closed before its end frame: {code} {reason}".strip())


def frames(url, headers, fields=None, open_timeout=10):
    """Yields every frame (`hello`, `sample`, `event`, `abort_modes`, then `end`) as a dict and
    stops after `end`. `fields`: sent as a `subscribe` first, so samples carry only those keys and
    `t_s`; the server narrows the samples after it reads the subscribe, and a replay may already
    be on its way then, so the samples sent before it are narrowed here. Leaving the loop early
    closes the connection."""
    keep = None if not fields else {"t_s", *fields}
    inbox = queue.Queue()
    loop = asyncio.new_event_loop()
    task_box = {}

    async def pump():
        # No Origin is sent: a loopback-bound server refuses any Origin but its own (403), and
        # the Host websockets sends is the URL's authority, the one the server checks.
        async with websockets.connect(url, extra_headers=headers, max_size=None,
                                      open_timeout=open_timeout, close_timeout=2) as ws:
            if fields:
                await ws.send(json.dumps({"type": "subscribe", "fields": list(fields)}))
            try:
                async for message in ws:
                    frame = json.loads(message)
                    inbox.put(frame)
                    if frame.get("type") == "end":
                        return
            except websockets.ConnectionClosed:  # a close other than 1000/1001 raises
                pass
            inbox.put(TelemetryClosed(ws.close_code, ws.close_reason or ""))

    def run():
        task_box["task"] = loop.create_task(pump())
        try:
            loop.run_until_complete(task_box["task"])
        except asyncio.CancelledError:
            pass
        except BaseException as e:  # the caller sees the connection's own error
            inbox.put(e)
        finally:
            inbox.put(_DONE)
            loop.close()

    thread = threading.Thread(target=run, name="lass-telemetry", daemon=True)
    thread.start()
    try:
        while True:
            item = inbox.get()
            if item is _DONE:
                return
            if isinstance(item, websockets.InvalidStatusCode):
                # The upgrade's refusal (404: no such run, 403, 503): its body is not exposed
                # by websockets 10, the status is.
                raise LassError(item.status_code, "telemetry WebSocket refused",
                                method="GET", url=url) from item
            if isinstance(item, BaseException):
                raise item
            if keep is not None and item.get("type") == "sample":
                item["data"] = {k: v for k, v in item["data"].items() if k in keep}
            yield item
            if item.get("type") == "end":
                return
    finally:
        task = task_box.get("task")
        if task is not None and thread.is_alive():
            try:
                loop.call_soon_threadsafe(task.cancel)
            except RuntimeError:  # the loop closed meanwhile
                pass
        thread.join(timeout=5)

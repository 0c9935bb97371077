"""The error every failed request raises: the server's RFC 9457 problem details, kept whole."""


class LassError(Exception):
    """An HTTP error answered by `lass serve` (docs/api.md: every error is
    `application/problem+json`). `status`, `title`, `detail`, `type` as the server sent them;
    `errors` the validation list `[{"path", "message"}]` (JSON pointers into the request body, or
    `?name` for query parameters), empty when the problem names no field; `retry_after` the
    seconds of a 503's Retry-After header, or None."""

    def __init__(self, status, title="", detail="", errors=None, type=None, retry_after=None,
                 method=None, url=None):
        self.status = status
        self.title = title
        self.detail = detail
        self.errors = list(errors or [])
        self.type = type
        self.retry_after = retry_after
        self.method = method
        self.url = url
        super().__init__(self._message())

    def _message(self):
        head = f"{self.status} {self.title}".strip()
        if self.detail:
            head += f": {self.detail}"
        if self.method and self.url:
            head += f" ({self.method} {self.url})"
        fields = "; ".join(f"{e.get('path', '')}: {e.get('message', '')}" for e in self.errors)
        return f"{head} [{fields}]" if fields else head

    @classmethod
    def from_response(cls, response):
        """The problem document of a response; a body that is not one (a proxy's page) keeps its
        first 200 characters as the detail."""
        try:
            problem = response.json()
        except ValueError:
            problem = None
        if not isinstance(problem, dict):
            problem = {"title": response.reason or "", "detail": response.text[:200]}
        retry = response.headers.get("Retry-After")
        return cls(problem.get("status", response.status_code), problem.get("title", ""),
                   problem.get("detail", ""), problem.get("errors"), problem.get("type"),
                   float(retry) if retry and retry.strip().isdigit() else None,
                   response.request.method if response.request is not None else None,
                   response.url)

"""Warnings collected during sync, each naming the datablock (and node)."""


class SyncError(Exception):
    """The scene cannot be rendered at all (for example, no camera)."""


class SyncLog:
    def __init__(self):
        self.warnings = []
        self._seen = set()

    def warn(self, owner, message, node=None):
        text = f"{owner}: {message}" if node is None else f"{owner} / node '{node}': {message}"
        if text not in self._seen:
            self._seen.add(text)
            self.warnings.append(text)

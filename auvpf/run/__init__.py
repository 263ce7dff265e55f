"""Run orchestration: from a validated mission to records (:mod:`.problem`), the start
rules of section 13.5 (:mod:`.feasibility`), mission geometry and metrics
(:mod:`.missions`), and the chunked integration into a result (:mod:`.simulate`).
A damaged numba cache file is a cache miss (:mod:`.numba_cache`, installed here, before
any compiled call).
"""

from auvpf.run import numba_cache

numba_cache.install()

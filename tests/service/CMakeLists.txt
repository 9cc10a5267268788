# SPDX-License-Identifier: GPL-3.0-or-later
# Service and packaging tests (filled in by the live-use issue).

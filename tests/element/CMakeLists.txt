# SPDX-License-Identifier: GPL-3.0-or-later
# element tests (filled in by their issue).

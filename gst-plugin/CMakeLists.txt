# SPDX-License-Identifier: GPL-3.0-or-later
# The retexture GStreamer element (filled in by the element issue).

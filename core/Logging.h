#pragma once

#include <QLoggingCategory>

// Dotted categories, filtered with QT_LOGGING_RULES or --log-rules ("stereoavoid.*.debug=true").
Q_DECLARE_LOGGING_CATEGORY(lcCore)

#include "core/teleop/SuggestionStream.h"

#include <QHostInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>

#include <cmath>

namespace stereoavoid {

std::expected<std::unique_ptr<SuggestionStream>, std::string> SuggestionStream::open(const std::string &hostAndPort)
{
    const QString text = QString::fromStdString(hostAndPort);
    const qsizetype colon = text.lastIndexOf(QLatin1Char(':'));
    bool ok = false;
    const uint port = colon > 0 ? text.mid(colon + 1).toUInt(&ok) : 0;
    if (colon <= 0 || !ok || port == 0 || port > 65535)
        return std::unexpected("'" + hostAndPort + "' is not HOST:PORT with a port from 1 to 65535");
    QString host = text.left(colon);
    if (host.startsWith(QLatin1Char('[')) && host.endsWith(QLatin1Char(']')))
        host = host.mid(1, host.size() - 2);

    std::unique_ptr<SuggestionStream> stream(new SuggestionStream);
    if (!stream->m_host.setAddress(host)) {
        const QHostInfo info = QHostInfo::fromName(host);
        if (info.addresses().isEmpty())
            return std::unexpected("cannot resolve '" + host.toStdString() + "': " + info.errorString().toStdString());
        stream->m_host = info.addresses().constFirst();
    }
    stream->m_port = static_cast<quint16>(port);
    return stream;
}

QByteArray SuggestionStream::encode(const SuggestionMessage &m)
{
    QJsonArray windows;
    for (int k = 0; k < kWindowCount; ++k) {
        const WindowSummary &w = m.windows[static_cast<std::size_t>(k)];
        windows.append(QJsonObject{{"name", QLatin1String(windowName(k).data())},
                                   {"fraction", w.fraction},
                                   {"mean", std::isfinite(w.mean) ? QJsonValue(w.mean) : QJsonValue()}});
    }
    QJsonObject o{{"sequence", m.sequence},
                  {"datagram", m.datagram},
                  {"sent_ms", static_cast<qint64>(m.sentUnixMs)},
                  {"suggestion", QString::fromStdString(m.suggestion)},
                  {"method", QString::fromStdString(m.method)}};
    if (m.hasWindows) {
        o.insert("timestamp_us", static_cast<qint64>(m.timestampUs));
        o.insert("raw", QString::fromStdString(m.raw));
        o.insert("windows", windows);
        o.insert("latency_ms", m.latencyMs);
    }
    if (!m.reason.empty())
        o.insert("reason", QString::fromStdString(m.reason));
    return QJsonDocument(o).toJson(QJsonDocument::Compact);
}

std::expected<void, std::string> SuggestionStream::send(const SuggestionMessage &message)
{
    const QByteArray datagram = encode(message);
    if (m_socket.writeDatagram(datagram, m_host, m_port) != datagram.size())
        return std::unexpected("sending to " + m_host.toString().toStdString() + ":" + std::to_string(m_port) + " failed: " + m_socket.errorString().toStdString());
    return {};
}

} // namespace stereoavoid

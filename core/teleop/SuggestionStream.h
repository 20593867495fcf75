#pragma once

#include "core/io/FrameReport.h"

#include <QHostAddress>
#include <QUdpSocket>

#include <expected>
#include <memory>
#include <string>

namespace stereoavoid {

// What the robot side is told about one frame, or that there is no fresh suggestion.
struct SuggestionMessage {
    long long sequence = 0;        // the frame number
    long long datagram = 0;        // grows by one with every datagram sent (1 for the first)
    std::int64_t sentUnixMs = 0;   // when it was sent (milliseconds since the epoch)
    std::int64_t timestampUs = 0; // capture time of the frame
    std::string suggestion;        // the held suggestion, or "stop" when stale
    std::string raw;               // the selected method's outcome for this frame
    std::string method;
    std::array<WindowSummary, kWindowCount> windows{};
    bool hasWindows = true; // a stop says nothing about the windows
    double latencyMs = 0.0;
    std::string reason; // why "stop"
};

// One JSON datagram per message to HOST:PORT (--udp). Only sends; nothing listens on a port.
class SuggestionStream
{
public:
    // "127.0.0.1:5600", "robot.local:5600".
    static std::expected<std::unique_ptr<SuggestionStream>, std::string> open(const std::string &hostAndPort);

    std::expected<void, std::string> send(const SuggestionMessage &message);
    static QByteArray encode(const SuggestionMessage &message);

private:
    SuggestionStream() = default;
    QUdpSocket m_socket;
    QHostAddress m_host;
    quint16 m_port = 0;
};

} // namespace stereoavoid
